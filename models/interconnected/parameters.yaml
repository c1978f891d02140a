# The roll-plane interconnection of one axle (paper Sec. 4.3, Eqs. 41-52); sources in
# docs/reproduction.md ("Interconnected suspensions").
interconnect_diameter: 4.24 mm   # 1.41e-5 m^2, the published HIS set (REFERENCE.md)
interconnect_cq: 0.7             # same source
hose_diameter: 13 mm             # same source
hose_length: 2.5 m               # same source: the cross-over hoses
