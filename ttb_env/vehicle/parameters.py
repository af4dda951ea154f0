"""Coach parameter sets (SI units) with their sources; every value a publication does
not give is listed in ``assumed``.

Suspension values are *per element*: primary per axle box (4 per bogie), secondary per
side of a bogie (2 per bogie); the yaw damper and anti-roll bar are rotational, per
bogie, between bogie and car body.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace


@dataclass(frozen=True)
class CoachParams:
    name: str
    source: str
    # masses (kg) and inertias (kg m^2): roll Ix, pitch Iy, yaw Iz
    m_c: float
    I_c: tuple[float, float, float]
    m_b: float
    I_b: tuple[float, float, float]
    m_w: float
    I_w: tuple[float, float, float]
    # geometry (m)
    length: float                # coach length (over couplers)
    half_bogie_distance: float   # lc: car-body centre to bogie centre
    half_wheelbase: float        # lt: bogie centre to axle
    wheel_radius: float
    half_contact_base: float     # b: half distance between rolling circles
    primary_half_span: float     # lateral half distance of the primary springs
    secondary_half_span: float   # lateral half distance of the secondary springs
    h_c: float                   # car-body centre of mass above rail
    h_b: float                   # bogie frame centre of mass above rail
    h_s: float                   # secondary suspension plane above rail
    # primary, per axle box: stiffness (N/m) and damping (N s/m) in x, y, z
    k_p: tuple[float, float, float]
    c_p: tuple[float, float, float]
    # secondary, per side: x, y, z
    k_s: tuple[float, float, float]
    c_s: tuple[float, float, float]
    yaw_damping: float           # N m s/rad, per bogie (bogie-car body relative yaw)
    anti_roll: float             # N m/rad, per bogie (relative roll)
    bumpstop_gap: float = 0.030  # free lateral gap (m)
    bumpstop_travel: float = 0.020  # travel over which the stiffness grows to its max
    bumpstop_k: float = 5e6      # N/m reached after bumpstop_travel
    assumed: tuple[str, ...] = field(default=())

    def with_(self, **kw) -> "CoachParams":
        return replace(self, **kw)

    @property
    def mass(self) -> float:
        return self.m_c + 2 * self.m_b + 4 * self.m_w

    def static_wheel_load(self, g: float = 9.81) -> float:
        """Q0 (N): the coach's weight shared by its 8 wheels (centred car body)."""
        return self.mass * g / 8.0

_CASE_A_ASSUMED = ("length", "half_bogie_distance", "wheel_radius", "half_contact_base",
                   "primary_half_span", "secondary_half_span", "h_c", "h_b", "h_s", "k_p[x]",
                   "k_s[x]", "c_p[x]", "c_s[x]", "I_w", "bumpstop_gap", "bumpstop_travel",
                   "bumpstop_k")

CASE_A_MOTOR = CoachParams(
    name="case-a-motor", source="Railway Bridge Runability Safety Analysis in a Vessel "
    "Collision Event (2023), Table A1 (H and M coaches); typical 26 m double-deck values "
    "for the rest (case-studies.md)",
    m_c=45000.0, I_c=(1.40e5, 2.35e6, 2.25e6), m_b=4.50e3, I_b=(3.36e3, 8.55e3, 7.25e3),
    m_w=2000.0, I_w=(1000.0, 100.0, 1000.0),
    length=26.4, half_bogie_distance=9.5, half_wheelbase=1.15, wheel_radius=0.46,
    half_contact_base=0.75, primary_half_span=1.0, secondary_half_span=1.25,
    h_c=1.9, h_b=0.6, h_s=0.9,
    k_p=(1.0e7, 2.00e6, 2.86e6), c_p=(0.0, 6.70e3, 3.44e4),
    k_s=(3.20e5, 3.20e5, 1.01e6), c_s=(0.0, 1.70e4, 3.15e4),
    yaw_damping=8.0e4, anti_roll=3.40e6, assumed=_CASE_A_ASSUMED + ("I_w[pitch]",))

CASE_A_TRAILER = CASE_A_MOTOR.with_(
    name="case-a-trailer", source=CASE_A_MOTOR.source.replace("H and M", "T"),
    m_c=52800.0, I_c=(1.64e5, 2.76e6, 2.64e6), m_b=4.20e3, I_b=(3.14e3, 7.98e3, 6.77e3),
    m_w=1500.0, half_wheelbase=1.25, k_p=(1.0e7, 2.00e6, 3.00e6),
    k_s=(3.70e5, 3.70e5, 1.01e6), c_s=(0.0, 2.42e4, 3.70e4))

MANCHESTER = CoachParams(
    name="manchester-benchmark", source="Iwnicki, The Manchester Benchmarks for Rail "
    "Vehicle Simulation, VSD 30 (1998) 295 (vehicle 1), values as in physics.md §6",
    m_c=32000.0, I_c=(5.68e4, 1.97e6, 1.97e6), m_b=2615.0, I_b=(1722.0, 1476.0, 3067.0),
    m_w=1813.0, I_w=(1120.0, 112.0, 1120.0),
    length=24.0, half_bogie_distance=9.5, half_wheelbase=1.28, wheel_radius=0.46,
    half_contact_base=0.75, primary_half_span=1.0, secondary_half_span=1.0,
    h_c=1.8, h_b=0.6, h_s=0.9,
    k_p=(31.39e6, 3.884e6, 1.22e6), c_p=(0.0, 0.0, 4.0e3),
    k_s=(160e3, 160e3, 430e3), c_s=(0.0, 0.0, 20e3),
    yaw_damping=0.0, anti_roll=0.0,
    assumed=("length", "primary_half_span", "secondary_half_span", "h_c", "h_b", "h_s",
             "I_w[pitch]", "c_s[y]", "bumpstop_gap", "bumpstop_travel", "bumpstop_k"))

METRO_B = CoachParams(
    name="metro-b-case-d", source="Dynamic Characteristics of Metro Vehicle under Thermal "
    "Deformation of Long-Span Cable-Stayed Bridge (published B-type car values)",
    m_c=41610.0, I_c=(0.9e5, 1708.23e3, 1.6e6), m_b=4280.0, I_b=(2.0e3, 2486.0, 3.0e3),
    m_w=1860.0, I_w=(1036.0, 100.0, 1036.0),
    length=19.5, half_bogie_distance=7.85, half_wheelbase=1.25, wheel_radius=0.42,
    half_contact_base=0.75, primary_half_span=1.0, secondary_half_span=1.0,
    h_c=1.6, h_b=0.55, h_s=0.85,
    k_p=(1.0e7, 3.0e6, 1.07e6), c_p=(0.0, 0.0, 1.5e4),
    k_s=(1.55e5, 1.55e5, 1.55e5), c_s=(0.0, 3.0e4, 2.0e4),
    yaw_damping=5.0e4, anti_roll=1.0e6,
    assumed=("I_c[roll]", "I_c[yaw]", "I_b[roll]", "I_b[yaw]", "length", "primary_half_span",
             "secondary_half_span", "h_c", "h_b", "h_s", "k_p[x]", "k_p[y]", "c_p", "c_s",
             "yaw_damping", "anti_roll", "I_w[pitch]", "bumpstop_gap", "bumpstop_travel",
             "bumpstop_k"))

HIGH_SPEED = CoachParams(
    name="high-speed-mpe2019", source="Hindawi MPE 2019/7163732, Table 2 (open access)",
    m_c=28000.0, I_c=(84560.0, 1.10273e6, 1.10273e6), m_b=3000.0, I_b=(2106.0, 1800.0, 2600.0),
    m_w=2400.0, I_w=(1029.0, 100.0, 1029.0),
    length=25.0, half_bogie_distance=8.75, half_wheelbase=1.25, wheel_radius=0.43,
    half_contact_base=0.7465, primary_half_span=1.0, secondary_half_span=1.23,
    h_c=1.7, h_b=0.6, h_s=0.85,
    k_p=(85e6, 15e6, 1.1e6), c_p=(0.0, 10e3, 20e3),
    k_s=(0.2e6, 0.2e6, 0.2e6), c_s=(0.0, 30e3, 10e3),
    yaw_damping=3.0e5, anti_roll=1.0e6,
    assumed=("I_c[pitch]", "I_b[pitch]", "I_w[pitch]", "length", "h_c", "h_b", "h_s",
             "yaw_damping (series stiffness and blow-off not modelled)", "anti_roll",
             "bumpstop_gap", "bumpstop_travel", "bumpstop_k"))

COACHES = {p.name: p for p in (CASE_A_MOTOR, CASE_A_TRAILER, MANCHESTER, METRO_B, HIGH_SPEED)}

# trains: ordered coach names; coupling gap between coaches (m) is part of each length
TRAINS = {
    "case-a-double-deck": ("case-a-motor", "case-a-trailer", "case-a-trailer", "case-a-motor",
                           "case-a-motor", "case-a-trailer", "case-a-trailer", "case-a-motor"),
    "manchester-benchmark": ("manchester-benchmark",),
    "metro-b-case-d": ("metro-b-case-d",) * 6,
    "high-speed-mpe2019": ("high-speed-mpe2019",) * 8,
}
