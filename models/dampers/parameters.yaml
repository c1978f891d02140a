# Damper data shared by every damper subsystem, so the rig, the quarter car and the truck
# use the same dampers; an instance may override any of them.
# Paper values where it gives them (its Abbreviations table); the rest chosen once, with
# sources, in docs/reproduction.md ("Damper parameters").
piston_diameter: 60 mm            # chosen: heavy-truck strut size
rod_diameter: 30 mm               # chosen
stroke: 200 mm                    # chosen
dead_volume: 50 cm^3              # paper: vol0, each chamber
piston_orifice_diameter: 3 mm     # chosen: 18-21 kN at 0.34 m/s (hydraulic), paper 14-26 kN
chamber_pressure: 7 MPa           # chosen = the accumulators' initial pressure
accumulator_volume: 0.2 L         # chosen
precharge: 5.3 MPa                # paper: P_a
accumulator_pressure: 7 MPa       # paper: P_LL, P_LU
gamma: 1.4                        # adiabatic gas at ride frequencies
cracking_pressure: 0.5 MPa        # paper: P_crack,i
check_valve_gradient: 1 L/min/bar # paper: grad_i
# Active damper (models/dampers/active_proposed_hpd.yaml): a 4/3 servo valve between a
# supply, a tank and the two chambers; sources in docs/reproduction.md ("Active damper").
supply_pressure: 14 MPa           # chosen: twice the chamber pressure, so that a closed
                                  # valve's leakage holds the chambers near 7 MPa
valve_area: 2.3 mm^2              # chosen: 12 L/min (the paper's pump) at 7 MPa across an edge
valve_frequency: 100 rad/s        # Hopsan's servo-valve default (REFERENCE.md)
valve_damping: 0.8                # paper: control valve damping ratio
