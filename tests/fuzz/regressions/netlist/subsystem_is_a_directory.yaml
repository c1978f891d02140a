components:
  s: {subsystem: ../quarter_car}
