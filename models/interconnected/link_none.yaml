# No interconnection: the axle's two dampers work on their own (the standalone truck).
subsystem: link_none
ports:
  left_rebound: ~
  left_compression: ~
  right_rebound: ~
  right_compression: ~
components: {}
