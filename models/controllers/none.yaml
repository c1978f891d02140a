# No controller: the interface of the corner controllers, with nothing behind it.
subsystem: no_controller
ports:
  measurement: ~
  command: ~
components: {}
