"""Coach parameter sets (SI units) with their sources; every value a publication does
not give is listed in ``assumed``.

Suspension values are *per element*: primary per axle box (4 per bogie), secondary per
side of a bogie (2 per bogie); ``yaw_damping`` (a rotational dashpot)
and the anti-roll bar are rotational, per bogie, between bogie and car body; a set that
models its yaw and secondary lateral dampers as components
(:class:`~ttb_env.vehicle.dampers.HydraulicDamper`: series stiffness, blow-off, their
own arm and height) lists them in ``dampers`` and sets ``yaw_damping`` to 0. A source that
tabulates per bogie is converted where its parameter set is written (case A: see
``_per_box``).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

from ..registry import COACHES, TRAINS
from .dampers import HydraulicDamper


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
    # hydraulic dampers as components (Maxwell, blow-off), between bogie and car body
    dampers: tuple[HydraulicDamper, ...] = field(default=())

    def __post_init__(self):
        if any(d.axis == "x" for d in self.dampers) and self.yaw_damping != 0.0:
            raise ValueError(f"coach {self.name!r}: yaw_damping = {self.yaw_damping} N m s/rad "
                             "beside yaw dampers as components; set it to 0 (the dampers "
                             "hold the bogie's yaw)")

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

# Case A, Table A1 of the vessel-collision study, read PER BOGIE: every primary and
# secondary value is the sum over one bogie (4 axle boxes, 2 air springs). The reading was
# decided from the car-body frequencies of the study's Table 3 (wheelsets fixed): per
# element (axle box / side) gives 0.72 / 1.10 / 1.39 Hz (lateral / yaw / vertical, H-M
# coach) against the published 0.46 / 0.76 / 0.90; per bogie gives 0.47 / 0.75 / 0.91;
# per coach 0.38 / 0.55 / 0.69 (docs/case-a.md). The vertical (bounce) frequency
# depends on published values only, so it fixes the reading. The yaw damper and the
# anti-roll bar are rotational and per bogie already.
_PRIMARY_BOXES_PER_BOGIE = 4
_AIR_SPRINGS_PER_BOGIE = 2


def _per_box(*bogie_values: float) -> tuple[float, ...]:
    return tuple(v / _PRIMARY_BOXES_PER_BOGIE for v in bogie_values)


def _per_air_spring(*bogie_values: float) -> tuple[float, ...]:
    return tuple(v / _AIR_SPRINGS_PER_BOGIE for v in bogie_values)


# ASSUMED, CALIBRATED: half_bogie_distance is the one unpublished value fitted, per coach
# type, to the published car-body yaw frequency (0.76 Hz H/M, 0.83 Hz T); lateral and
# vertical are then predictions (tests/test_vehicle_modes.py). H/M: 9.6 m (bogie centres
# 19.2 m, the typical 19 m of a 26 m double-deck coach); T: 10.7 m (21.4 m). The primary
# longitudinal stiffness (1.0e7 N/m per box) and the secondary longitudinal stiffness
# (= lateral, air-spring shear) are assumed, as before.
# Case A's yaw damper (issue 31). Table A1 gives 8.00e4 "N s/rad", not a unit of rotational
# damping, and 10-30 times below the yaw damping of any coach run above 160 km/h: on the
# study's 0.15 worn pair the coach would hunt from 90-100 km/h, where the study runs its
# train stable to 60 m/s. Read as the double-deck coach class's dampers: the public set of
# Zhai's speed-raised passenger car (Vehicle-Track Coupled Dynamics, appendix; the set whose
# vertical part is TTB-2D's double-deck coach, docs/vehicles.md): two per bogie at a
# 1.3 m half span, series stiffness 4 MN/m, 13.2 kN at 0.01 m/s, 20.5 kN at 0.03 m/s,
# 25.75 kN from 0.2 m/s (ASSUMED for case A: the class's, not the study's). The
# published 8.0e4 N m s/rad stays selectable as case-a-motor-table-a1 / -trailer-table-a1.
# Axis height: the secondary suspension's (ASSUMED).
_ZHAI_YAW_DAMPER = HydraulicDamper(
    velocity_m_s=(0.01, 0.03, 0.2), force_N=(13.2e3, 20.5e3, 25.75e3), end_slope_Ns_m=0.0,
    series_stiffness_N_m=4e6, axis="x", per_bogie=2, half_span_m=1.3, height_m=0.9,
    source="Zhai, Vehicle-Track Coupled Dynamics, appendix: speed-raised passenger car "
           "(ASSUMED for case A)")

CASE_A_MOTOR = CoachParams(
    name="case-a-motor", source="Railway Bridge Runability Safety Analysis in a Vessel "
    "Collision Event (2023), Table A1 (H and M coaches, suspension per bogie) and Table 3 "
    "(car-body frequencies, calibration); typical 26 m double-deck values for the rest "
    "(ASSUMED, the publication gives none; docs/case-a.md lists each)",
    m_c=45000.0, I_c=(1.40e5, 2.35e6, 2.25e6), m_b=4.50e3, I_b=(3.36e3, 8.55e3, 7.25e3),
    m_w=2000.0, I_w=(1000.0, 100.0, 1000.0),
    length=26.4, half_bogie_distance=9.6, half_wheelbase=1.15, wheel_radius=0.46,
    half_contact_base=0.75, primary_half_span=1.0, secondary_half_span=1.25,
    h_c=1.9, h_b=0.6, h_s=0.9,
    k_p=(1.0e7, *_per_box(2.00e6, 2.86e6)), c_p=(0.0, *_per_box(6.70e3, 3.44e4)),
    k_s=_per_air_spring(3.20e5, 3.20e5, 1.01e6), c_s=(0.0, *_per_air_spring(1.70e4, 3.15e4)),
    yaw_damping=0.0, anti_roll=3.40e6, dampers=(_ZHAI_YAW_DAMPER,),
    assumed=_CASE_A_ASSUMED + ("I_w[pitch]", "dampers (Zhai's speed-raised passenger car's "
                               "yaw dampers; Table A1's 8.0e4 is the what-if "
                               "case-a-motor-table-a1)"))

CASE_A_TRAILER = CASE_A_MOTOR.with_(
    name="case-a-trailer", source=CASE_A_MOTOR.source.replace("H and M", "T"),
    m_c=52800.0, I_c=(1.64e5, 2.76e6, 2.64e6), m_b=4.20e3, I_b=(3.14e3, 7.98e3, 6.77e3),
    m_w=1500.0, half_bogie_distance=10.7, half_wheelbase=1.25,
    k_p=(1.0e7, *_per_box(2.00e6, 3.00e6)),
    k_s=_per_air_spring(3.70e5, 3.70e5, 1.01e6), c_s=(0.0, *_per_air_spring(2.42e4, 3.70e4)))

# what-if: Table A1's yaw damping read as a rotational dashpot per bogie (N m s/rad)
CASE_A_MOTOR_TABLE_A1 = CASE_A_MOTOR.with_(
    name="case-a-motor-table-a1", dampers=(), yaw_damping=8.0e4,
    source=CASE_A_MOTOR.source + "; what-if: Table A1's yaw damping 8.0e4 as N m s/rad per "
    "bogie, no yaw dampers as components",
    assumed=_CASE_A_ASSUMED + ("I_w[pitch]",))
CASE_A_TRAILER_TABLE_A1 = CASE_A_TRAILER.with_(
    name="case-a-trailer-table-a1", dampers=(), yaw_damping=8.0e4,
    source=CASE_A_MOTOR_TABLE_A1.source.replace("H and M", "T"),
    assumed=CASE_A_MOTOR_TABLE_A1.assumed)

# Published car-body frequencies (Hz, wheelsets fixed) where a source gives them: the
# calibration targets of tests/test_vehicle_modes.py. The other bundled vehicles' sources
# publish none.
PUBLISHED_CARBODY_HZ = {
    "case-a-motor": {"lateral": 0.46, "yaw": 0.76, "vertical": 0.90},
    "case-a-trailer": {"lateral": 0.45, "yaw": 0.83, "vertical": 0.84},
    # Shock Vib. 2014/304219, Table 1: car-body bounce and pitch of the CRH3-geometry cars
    "crh3-motor": {"vertical": 0.84, "pitch": 0.97},
    "crh3-trailer": {"vertical": 0.75, "pitch": 0.84},
}

MANCHESTER = CoachParams(
    name="manchester-benchmark", source="Iwnicki, The Manchester Benchmarks for Rail "
    "Vehicle Simulation, VSD 30 (1998) 295 (vehicle 1), values as in docs/physics.md §6.3",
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

# MPE 2019 Table 2's yaw damper: series stiffness 10 MN/m, 300 kN s/m up to the blow-off
# force 3 kN (0.01 m/s), then 20 kN s/m, half arm 1.35 m; dampers per bogie not stated,
# 2 (the common layout, ASSUMED); axis at the secondary suspension's height (ASSUMED)
_MPE_YAW_DAMPER = HydraulicDamper(
    velocity_m_s=(0.01,), force_N=(3000.0,), end_slope_Ns_m=20e3, series_stiffness_N_m=10e6,
    axis="x", per_bogie=2, half_span_m=1.35, height_m=0.85,
    source="Hindawi MPE 2019/7163732, Table 2")

HIGH_SPEED = CoachParams(
    name="high-speed-mpe2019", source="Hindawi MPE 2019/7163732, Table 2 (open access)",
    m_c=28000.0, I_c=(84560.0, 1.10273e6, 1.10273e6), m_b=3000.0, I_b=(2106.0, 1800.0, 2600.0),
    m_w=2400.0, I_w=(1029.0, 100.0, 1029.0),
    length=25.0, half_bogie_distance=8.75, half_wheelbase=1.25, wheel_radius=0.43,
    half_contact_base=0.7465, primary_half_span=1.0, secondary_half_span=1.23,
    h_c=1.7, h_b=0.6, h_s=0.85,
    k_p=(85e6, 15e6, 1.1e6), c_p=(0.0, 10e3, 20e3),
    k_s=(0.2e6, 0.2e6, 0.2e6), c_s=(0.0, 30e3, 10e3),
    yaw_damping=0.0, anti_roll=1.0e6, dampers=(_MPE_YAW_DAMPER,),
    assumed=("I_c[pitch]", "I_b[pitch]", "I_w[pitch]", "length", "h_c", "h_b", "h_s",
             "dampers: 2 yaw dampers per bogie, at the secondary height", "anti_roll",
             "bumpstop_gap", "bumpstop_travel", "bumpstop_k"))


# Case B trains. No open table names CRH2 or CRH3 directly; the sets below are tables whose
# geometry matches each train (bogie centres 17.5 m and wheel radius 0.43 m: CRH2;
# 24.775 m cars with bogie centres 17.375 m: CRH3 / Velaro CN), as found by the project's
# literature search (docs/case-b.md lists the sources and conflicts).
# CRH2 (issue 31): where the MPE 2019 table's reading is open, the bogie family's published
# suspension, the CRH380A set (public parameter file Par_Vehicle_CRH380A_v6, citing a
# SIMPACK model and a CRH2 document): the MPE primary longitudinal 85 MN/m (per box or per
# wheelset not stated) against the family's rotary-arm node 13.72 + coil 0.98 MN/m per box;
# the primary lateral 15 MN/m against 5.52 + 0.98; yaw dampers with series stiffness and
# blow-off, where MPE's reading (dampers per bogie) is open too; the family's secondary
# lateral dampers in place of MPE's linear 30 kN s/m per side, and its 20 mm lateral stop.
_CRH380A_YAW_DAMPER = HydraulicDamper(
    velocity_m_s=(0.004,), force_N=(2452.5e3 * 0.004,), end_slope_Ns_m=49.95e3,
    series_stiffness_N_m=8.82e6, axis="x", per_bogie=2, half_span_m=1.35, height_m=0.740,
    source="CRH380A parameter file (Par_Vehicle_CRH380A_v6): 2 per bogie at 1.35 m, "
           "2452.5 kN s/m to 0.004 m/s, then 49.95 kN s/m, series 8.82 MN/m; axis height "
           "the secondary suspension's (ASSUMED)")
_CRH380A_LATERAL_DAMPER = HydraulicDamper(
    velocity_m_s=(0.1,), force_N=(58.8e3 * 0.1,), end_slope_Ns_m=24.6e3,
    series_stiffness_N_m=17.15e6, axis="y", per_bogie=2, height_m=0.740,
    source="CRH380A parameter file: secondary lateral dampers, 4 per car, 58.8 kN s/m to "
           "0.1 m/s, then 24.6 kN s/m, series 17.15 MN/m; at the secondary height (ASSUMED)")

CRH2_MOTOR = HIGH_SPEED.with_(
    name="crh2-motor", source="CRH2-geometry car of Hindawi MPE 2019/7163732, Table 2 (as "
    "high-speed-mpe2019), pitch inertias from Huo & Dai, Shock Vib. 2019/2015465, Table 1 "
    "(scaled by the car-body mass ratio 28/34.5); heights from the published offsets; "
    "primary longitudinal and lateral stiffness, yaw and secondary lateral dampers and the "
    "lateral stop of the CRH380A set (the CRH2 family's, docs/vehicles.md)",
    I_c=(84560.0, 1.27e6, 1.10273e6), I_b=(2106.0, 1722.0, 2600.0), I_w=(1029.0, 84.0, 1029.0),
    h_c=1.592, h_b=0.578, h_s=0.740,
    k_p=(13.72e6 + 0.98e6, 5.52e6 + 0.98e6, 1.1e6), c_s=(0.0, 0.0, 10e3),
    yaw_damping=0.0, anti_roll=2.5e6, bumpstop_gap=0.020,
    dampers=(_CRH380A_YAW_DAMPER, _CRH380A_LATERAL_DAMPER),
    assumed=("I_c[pitch] (scaled from Shock Vib. 2019)", "I_w[roll]", "length",
             "dampers' axis height", "anti_roll", "bumpstop_travel", "bumpstop_k"))

CRH2_TRAILER = CRH2_MOTOR.with_(
    name="crh2-trailer", source=CRH2_MOTOR.source + "; trailer bogie by rule",
    m_b=2400.0, I_b=(0.8 * 2106.0, 0.8 * 1722.0, 0.8 * 2600.0),
    assumed=CRH2_MOTOR.assumed + ("m_b, I_b (trailer: motor bogie less its traction "
                                  "motors, ratio 2.4/3.2 of the CRH3-geometry set)",))

_CRH3_SOURCE = ("CRH3-geometry cars of Hindawi SCHM 2024/3271106, Table 2 (per axle box and "
                "per air spring); damping of Shock Vib. 2014/304219, Table 1 (the same "
                "masses; per bogie / wheelset there, halved here), whose published car-body "
                "bounce and pitch frequencies are the check of tests/test_vehicle_modes.py")
# CRH3's yaw damping (ASSUMED before: 2e6 N m s/rad per bogie) as two linear dampers per
# bogie at the MPE 2019 geometry's 1.35 m half span (2e6 / (2 x 1.35^2) = 548.7 kN s/m
# each), in series with the MPE 2019 damper's 10 MN/m: no source gives a CRH3 / Velaro
# damper (docs/vehicles.md); axis at the secondary height (ASSUMED)
_CRH3_C = 2.0e6 / (2 * 1.35**2)
_CRH3_YAW_DAMPER = HydraulicDamper(
    velocity_m_s=(0.1,), force_N=(_CRH3_C * 0.1,), end_slope_Ns_m=_CRH3_C,
    series_stiffness_N_m=10e6, axis="x", per_bogie=2, half_span_m=1.35, height_m=0.90,
    source="ASSUMED: the CRH3 set's 2e6 N m s/rad as 2 linear dampers per bogie at 1.35 m, "
           "series stiffness of Hindawi MPE 2019/7163732, Table 2")

CRH3_MOTOR = CoachParams(
    name="crh3-motor", source=_CRH3_SOURCE + " (motor car)",
    m_c=48000.0, I_c=(1.15e5, 2.7e6, 2.7e6), m_b=3200.0, I_b=(3.2e3, 7.2e3, 6.8e3),
    m_w=2400.0, I_w=(1.2e3, 120.0, 1.2e3),
    length=24.775, half_bogie_distance=8.6875, half_wheelbase=1.25, wheel_radius=0.46,
    half_contact_base=0.7465, primary_half_span=1.0, secondary_half_span=0.95,
    h_c=1.70, h_b=0.60, h_s=0.90,
    k_p=(15e6, 3.0e6, 1.04e6), c_p=(0.0, 0.0, 30e3),
    k_s=(2.4e5, 2.4e5, 4.0e5), c_s=(0.0, 3.0e4, 45e3),
    yaw_damping=0.0, anti_roll=2.5e6, dampers=(_CRH3_YAW_DAMPER,),
    assumed=("wheel_radius (CRH3 920 mm wheels)", "half_contact_base", "I_w[pitch]", "k_p[x]",
             "k_s[x] (= k_s[y])", "dampers (yaw: 2e6 N m s/rad as 2 per bogie at 1.35 m, "
             "series stiffness of the MPE 2019 damper)", "anti_roll", "bumpstop_gap",
             "bumpstop_travel", "bumpstop_k"))

CRH3_TRAILER = CRH3_MOTOR.with_(
    name="crh3-trailer", source=_CRH3_SOURCE + " (trailer car)",
    m_c=44000.0, I_c=(1.0e5, 2.7e6, 2.7e6), m_b=2400.0, I_b=(1.8e3, 2.2e3, 2.2e3),
    I_w=(1.1e3, 120.0, 1.1e3), k_p=(15e6, 5.0e6, 0.70e6), c_p=(0.0, 0.0, 40e3),
    k_s=(2.8e5, 2.8e5, 3.0e5), c_s=(0.0, 2.5e4, 40e3))

# Case C: no open parameter table of a Chinese A-type car was found. Geometry is the
# typical A-type car (22 m body, 15.7 m bogie centres, 2.5 m wheelbase, 840 mm wheels);
# masses, inertias and primary suspension are those of the metro motor car of Hindawi MPE
# 2020/1584624, Tables 5-6 (a 3M2T train whose masses point to a B-type car, loaded to its
# quota, per axle box); the rest is ASSUMED, typical of metro air-spring bogies.
METRO_A = CoachParams(
    name="metro-a", source="typical Chinese A-type metro car geometry; masses, inertias and "
    "primary suspension of the metro motor car of Hindawi MPE 2020/1584624, Tables 5-6 "
    "(quota load, per axle box)",
    m_c=37400.0, I_c=(35.3e3, 1.447e6, 1.435e6), m_b=3420.0, I_b=(1.43e3, 1.85e3, 2.95e3),
    m_w=1539.0, I_w=(801.0, 104.0, 814.0),
    length=22.8, half_bogie_distance=7.85, half_wheelbase=1.25, wheel_radius=0.42,
    half_contact_base=0.7465, primary_half_span=1.0, secondary_half_span=0.95,
    h_c=1.50, h_b=0.50, h_s=0.85,
    k_p=(10.6e6, 7.8e6, 1.7e6), c_p=(0.0, 0.0, 15e3),
    k_s=(0.21e6, 0.21e6, 0.40e6), c_s=(0.0, 30e3, 20e3),
    yaw_damping=0.0, anti_roll=1.5e6,
    assumed=("length", "half_bogie_distance", "half_wheelbase", "wheel_radius",
             "half_contact_base", "primary_half_span", "secondary_half_span", "h_c", "h_b",
             "h_s", "c_p", "k_s[y] (= k_s[x])", "k_s[z]", "c_s", "anti_roll",
             "yaw_damping (0: metro bogies carry no yaw dampers)", "I_c[roll] (35 t m^2 as "
             "published, low for the body)", "bumpstop_gap", "bumpstop_travel", "bumpstop_k"))

# the bundled coaches, one entry each (ttb_env.registry.COACHES)
for _p in (CASE_A_MOTOR, CASE_A_TRAILER, CASE_A_MOTOR_TABLE_A1, CASE_A_TRAILER_TABLE_A1,
           MANCHESTER, METRO_B, HIGH_SPEED, CRH2_MOTOR,
           CRH2_TRAILER, CRH3_MOTOR, CRH3_TRAILER, METRO_A):
    COACHES.register(_p.name, _p)

@dataclass(frozen=True)
class TrainEntry:
    """A bundled train (``train.consist``): its coaches in order and what its
    longitudinal model (:func:`ttb_env.vehicle.longitudinal.parameters_for`) needs.

    Attributes
    ----------
    coaches : tuple of str
        Coach names of :data:`COACHES`, front to back (the coupling gap is part of each
        coach's length).
    frontal_area_m2 : float
        Frontal area (m^2), for the aerodynamic Davis C.
    motored : float or str
        Share of the train's mass on motored axles, or the name of its motor coach (the
        share is then those coaches' mass over the train's).
    traction : str
        ``"emu"``: starting force and power per tonne of the regional-EMU reference;
        ``"ice3"``: per tonne of the ICE 3.
    source : str
        Where the longitudinal values come from, ASSUMED marking assumptions.
    rotating_mass_factor : float
        Rotating-mass allowance (SUMO's EMU and ICE 3 value 0.04 by default).
    profile : str
        The wheel-rail pair of the line it runs on (``contact.profile = "train"``, the
        default): a name of :data:`~ttb_env.registry.PROFILE_PAIRS`.
    """

    coaches: tuple[str, ...]
    frontal_area_m2: float
    motored: float | str
    traction: str
    source: str
    rotating_mass_factor: float = 0.04
    profile: str = "new-0.05"

    def __post_init__(self):
        unknown = [c for c in self.coaches if c not in COACHES]
        if not self.coaches or unknown:
            raise ValueError(f"TrainEntry.coaches = {self.coaches!r}: coach names of COACHES "
                             f"({', '.join(COACHES)}); unknown {unknown}")
        if self.traction not in ("emu", "ice3"):
            raise ValueError(f"TrainEntry.traction = {self.traction!r}: must be 'emu' or 'ice3'")
        if isinstance(self.motored, str) and self.motored not in self.coaches:
            raise ValueError(f"TrainEntry.motored = {self.motored!r}: not a coach of the train")

    def __len__(self) -> int:
        return len(self.coaches)


# the bundled trains, one entry each (ttb_env.registry.TRAINS). Their pairs (issue 31): the
# case-B trains run their own wheels on 60N (chinese-network.md); the metro cars of cases
# C-E the network's geometry (60 kg rail at 1:40, 1353 mm back-to-back) with the closest
# sourced wheel, LMA, a derivative of the metro's LM, whose coordinates are not public
# (ASSUMED); case A its study's new pair, new-0.05 (its worn pair is the scenario's choice).
TRAINS.register("case-a-double-deck", TrainEntry(
    ("case-a-motor", "case-a-trailer", "case-a-trailer", "case-a-motor",
     "case-a-motor", "case-a-trailer", "case-a-trailer", "case-a-motor"),
    12.0, "case-a-motor", "emu",
    "motored share of the 4 case-a-motor coaches; frontal area 12 m^2 for the double deck "
    "(ASSUMED)", profile="new-0.05"))
TRAINS.register("case-a-double-deck-table-a1", TrainEntry(
    tuple(c + "-table-a1" for c in TRAINS["case-a-double-deck"].coaches), 12.0,
    "case-a-motor-table-a1", "emu",
    "what-if: case-a-double-deck with Table A1's yaw damping as a rotational dashpot "
    "(8.0e4 N m s/rad per bogie); longitudinal values as case-a-double-deck"))
TRAINS.register("manchester-benchmark", TrainEntry(
    ("manchester-benchmark",), 10.0, 1.0, "emu",
    "the benchmark defines no drive: the coach is ASSUMED to be a railcar powered on all "
    "axles; frontal area 10 m^2 (ASSUMED)", profile="mbench"))
TRAINS.register("metro-b-case-d", TrainEntry(
    ("metro-b-case-d",) * 6, 10.0, 4.0 / 6.0, "emu",
    "motored share 4/6 (ASSUMED: 4 motor cars of 6, the coach models do not say); frontal "
    "area 10 m^2 (ASSUMED)", profile="lma-60n"))
TRAINS.register("high-speed-mpe2019", TrainEntry(
    ("high-speed-mpe2019",) * 8, 10.0, 0.5, "ice3",
    "motored share 0.5 (ASSUMED: 4 motor cars of 8); frontal area 10 m^2 (ASSUMED)"))
# case B: as the study models them, 4 x (3 motor + 1 trailer) and 4 x (2 motor + 1 trailer)
TRAINS.register("crh2", TrainEntry(
    ("crh2-motor", "crh2-motor", "crh2-motor", "crh2-trailer") * 4, 11.0, 0.75, "ice3",
    "motored share 3/4 (12 motor cars of 16, as the case-B study's 4 x (3M + 1T)); frontal "
    "area 11 m^2 (ASSUMED)", profile="lma-60n"))
TRAINS.register("crh3", TrainEntry(
    ("crh3-motor", "crh3-motor", "crh3-trailer") * 4, 11.0, "crh3-motor", "ice3",
    "motored share of the 8 motor cars of 12 (4 x (2M + 1T)); frontal area 11 m^2 "
    "(ASSUMED)", profile="s1002cn-60n"))
TRAINS.register("metro-a", TrainEntry(
    ("metro-a",) * 6, 10.0, 4.0 / 6.0, "emu",
    "motored share 4/6 (ASSUMED); frontal area 10 m^2 (ASSUMED)", profile="lma-60n"))
