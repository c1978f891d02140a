"""Closed-form estimates for the dampers of models/dampers/ (docs/reproduction.md).

Read by hysteresis_estimate.py and locking_sweep.py. The damper data come from
models/dampers/parameters.yaml, the quarter car's from models/quarter_car/parameters.yaml,
and the fluid is hpsim's default (framework/core/fluid.hpp).

Small-signal network of a damper about its start state (all pressures p0), with the
extension z as input (v = dz/dt):
  node 1 rebound chamber   C1 dp1/dt = A_r v - G (p1 - p2) - g (p1 - p3)
  node 2 compression       C2 dp2/dt = -A_c v + G (p1 - p2) - g (p2 - p4)
  node 3 upper gas         Cg dp3/dt = g (p1 - p3)
  node 4 lower gas         Cg dp4/dt = g (p2 - p4)
  force T = A_r p1 - A_c p2 (+ a constant)
C = V / E for oil, Cg = V_gas / (gamma p0) for a gas charge, G the piston orifice's
conductance, g a check valve's (open, above cracking). K(i w) = T / z; for a linear damper
F = k' z + c' v, so at the velocity v* the two F-V branches lie at z = +-A sqrt(1 - (v*/(w A))^2)
and differ by the hysteresis 2 k' A sqrt(1 - (v*/(w A))^2).
"""
import math
import os
import re

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
MODELS = os.path.dirname(HERE)

# hpsim's default fluid (framework/core/fluid.hpp)
BULK_MODULUS = 1.5e9
AIR_FRACTION = 0.005
AIR_INDEX = 1.0
DENSITY = 850.0
VISCOSITY = 32e-6
P_ATM = 101325.0
L_PER_MIN_PER_BAR = 1e-3 / 60.0 / 1e5

_UNITS = {
    "": 1.0, "m": 1.0, "mm": 1e-3, "cm^3": 1e-6, "L": 1e-3, "Pa": 1.0, "MPa": 1e6,
    "bar": 1e5, "L/min/bar": L_PER_MIN_PER_BAR, "N/m": 1.0, "kg": 1.0, "N*s/m": 1.0,
    "s": 1.0, "rad/s": 1.0,
}


def read_parameters(path):
    """name -> SI value for the `name: number unit` lines of a parameters file."""
    values = {}
    with open(path) as handle:
        for line in handle:
            match = re.match(r"^(\w+):\s*([-+0-9.eE]+)\s*([^#\s]*)", line)
            if match and match.group(3) in _UNITS:
                values[match.group(1)] = float(match.group(2)) * _UNITS[match.group(3)]
    return values


def damper_parameters():
    return read_parameters(os.path.join(MODELS, "dampers", "parameters.yaml"))


def quarter_car_parameters():
    return read_parameters(os.path.join(MODELS, "quarter_car", "parameters.yaml"))


def bulk_modulus(p):
    """Effective bulk modulus E(p) of the oil with entrained air (fluid_properties.hpp)."""
    liquid = math.exp(-(p - P_ATM) / BULK_MODULUS)
    air = AIR_FRACTION * (P_ATM / p) ** (1.0 / AIR_INDEX)
    compliance = liquid / BULK_MODULUS + AIR_FRACTION / AIR_INDEX * P_ATM ** (
        1.0 / AIR_INDEX) * p ** (-(AIR_INDEX + 1.0) / AIR_INDEX)
    return (liquid + air) / compliance


class Damper:
    """Geometry and small-signal capacitances of the dampers at mid-stroke."""

    def __init__(self, values=None):
        v = values or damper_parameters()
        self.p0 = v["chamber_pressure"]
        self.area_c = math.pi / 4.0 * v["piston_diameter"] ** 2
        self.area_r = math.pi / 4.0 * (v["piston_diameter"] ** 2 - v["rod_diameter"] ** 2)
        self.area_rod = self.area_c - self.area_r
        self.volume_r = v["dead_volume"] + self.area_r * v["stroke"] / 2.0
        self.volume_c = v["dead_volume"] + self.area_c * v["stroke"] / 2.0
        self.bulk = bulk_modulus(self.p0)
        self.gas_volume = v["accumulator_volume"] * (
            v["precharge"] / v["accumulator_pressure"]) ** (1.0 / v["gamma"])
        self.gas_capacitance = self.gas_volume / (v["gamma"] * v["accumulator_pressure"])
        self.cracking = v["cracking_pressure"]
        self.gradient = v["check_valve_gradient"]
        self.orifice_area = math.pi / 4.0 * v["piston_orifice_diameter"] ** 2

    def locked_column_stiffness(self):
        """Rod on a locked oil column, the chambers joined by the orifice: E A_rod^2 / V."""
        return self.bulk * self.area_rod ** 2 / (self.volume_r + self.volume_c)

    def cracking_stroke(self, omega=0.0):
        """Stroke amplitude at which a chamber's pressure swing, valves shut, reaches the
        cracking pressure: p_crack V / (E A_rod) at low frequency, where the orifice keeps
        both chambers at the same pressure."""
        if omega == 0.0:
            return self.cracking / self.locked_column_stiffness() * self.area_rod
        pressures = self.stiffness(omega, self.laminar_conductance(), 0.0)[1]
        return self.cracking / max(abs(pressures[0]), abs(pressures[1]))

    def stiffness(self, omega, orifice, valve):
        """K(i omega) = T / z of the network; valve None: gas directly on the chambers."""
        s = 1j * omega
        y = np.zeros((4, 4), complex)

        def link(i, j, conductance):
            y[i, i] += conductance
            y[j, j] += conductance
            y[i, j] -= conductance
            y[j, i] -= conductance

        link(0, 1, orifice)
        c1 = self.volume_r / self.bulk
        c2 = self.volume_c / self.bulk
        if valve is None:
            y[0, 0] += s * (c1 + self.gas_capacitance)
            y[1, 1] += s * (c2 + self.gas_capacitance)
            y[2, 2] = y[3, 3] = 1.0
        else:
            link(0, 2, valve)
            link(1, 3, valve)
            y[0, 0] += s * c1
            y[1, 1] += s * c2
            y[2, 2] += s * self.gas_capacitance
            y[3, 3] += s * self.gas_capacitance
        p = np.linalg.solve(y, np.array([s * self.area_r, -s * self.area_c, 0.0, 0.0]))
        return self.area_r * p[0] - self.area_c * p[1], p

    def laminar_conductance(self, cq=0.7, lambda_crit=1000.0):
        """Small-dp conductance of the flow-number orifice: Cq ~ Cq_max 2 lambda / lambda_crit
        with lambda = D sqrt(2 dp / rho) / nu, so q = 4 Cq_max D A dp / (nu lambda_crit rho)."""
        diameter = math.sqrt(4.0 * self.orifice_area / math.pi)
        return 4.0 * cq * diameter * self.orifice_area / (VISCOSITY * lambda_crit * DENSITY)

    def locked_stiffness(self, omega):
        """K(i omega) with the check valves shut and the orifice laminar."""
        return self.stiffness(omega, self.laminar_conductance(), 0.0)[0]

    def turbulent_conductance(self, flow_amplitude, cq=0.7):
        """Describing-function conductance of q = Cq A sqrt(2 dp / rho) at a flow amplitude:
        the fundamental of dp for q = Q sin(wt) is 8/(3 pi) dp(Q)."""
        dp = (flow_amplitude / (cq * self.orifice_area)) ** 2 * DENSITY / 2.0
        return flow_amplitude / (8.0 / (3.0 * math.pi) * dp)

    def harmonic_balance(self, omega, amplitude, valve):
        """K with the orifice's conductance made consistent with its own flow amplitude."""
        orifice = 1e-10
        for _ in range(200):
            k, p = self.stiffness(omega, orifice, valve)
            flow = abs(orifice * (p[0] - p[1])) * amplitude
            orifice = 0.5 * orifice + 0.5 * self.turbulent_conductance(flow)
        return self.stiffness(omega, orifice, valve)[0], orifice


def hysteresis(k, omega, amplitude, velocity):
    """Width of a linear damper's F-V loop at +-velocity: 2 k' A sqrt(1 - (v/(w A))^2)."""
    ratio = velocity / (omega * amplitude)
    return 2.0 * k.real * amplitude * math.sqrt(max(0.0, 1.0 - ratio * ratio))


def locked_quarter_car_stroke_gain(frequency, strut_stiffness, car=None):
    """|stroke / road| of the quarter car whose strut has the (complex) stiffness
    strut_stiffness; the tyre damps its deflection rate (paper Eq. 19), as the quarter
    cars' vehicle.tyre_vertical does with damping_on: relative."""
    q = car or quarter_car_parameters()
    s = 2j * math.pi * frequency
    k = strut_stiffness
    # [m_s s^2 + k, -k; -k, m_us s^2 + c_t s + k + k_t] [x_s; x_u] = [0; (k_t + c_t s) z]
    matrix = np.array([[q["m_s"] * s * s + k, -k],
                       [-k, q["m_us"] * s * s + q["c_us"] * s + k + q["k_us"]]])
    x = np.linalg.solve(matrix, np.array([0.0, q["k_us"] + q["c_us"] * s]))
    return abs(x[0] - x[1])
