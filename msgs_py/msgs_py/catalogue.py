"""The channel catalogue: every channel a rigtwin rig publishes, with its conventions.

Conventions (all channels, all topics and files):

* rig frame z up; SI units.
* Accelerations are what an accelerometer reads: specific force (0 in free fall, +1 g at rest),
  positive headward (+z), so an impact deceleration is positive.  Unit m/s^2.
* Load-cell forces are positive in compression.  Unit N.
* Strokes are positive as the absorber (or crush column) shortens.  Unit m.
"""
from __future__ import annotations

from dataclasses import dataclass

G0 = 9.80665  # standard gravity, m/s^2

ACCEL_SIGN = "+z headward; specific force (0 in free fall, +1 g at rest)"
FORCE_SIGN = "+ compression"
STROKE_SIGN = "+ as the absorber shortens"


@dataclass(frozen=True)
class Channel:
    """One catalogue entry."""

    id: str
    quantity: str  # acceleration | force | displacement
    unit: str
    sign: str
    default_cfc: int
    iso_code: str  # ISO/TS 13499 channel code (raw, filter class P)
    meaning: str


_ENTRIES = [
    Channel("carriage_az", "acceleration", "m/s^2", ACCEL_SIGN, 180, "10SLED000000ACZP",
            "base of the dropped assembly (carriage), vertical"),
    Channel("floor_az", "acceleration", "m/s^2", ACCEL_SIGN, 180, "10FLOR000000ACZP",
            "cabin floor above the subfloor columns, at the seat tracks"),
    Channel("seat_pan_az", "acceleration", "m/s^2", ACCEL_SIGN, 180, "10SEAT000000ACZP",
            "seat pan (moving bucket), vertical; DRI input"),
    Channel("pelvis_az", "acceleration", "m/s^2", ACCEL_SIGN, 180, "11PELV0000H2ACZP",
            "ATD pelvis, vertical"),
    Channel("chest_az", "acceleration", "m/s^2", ACCEL_SIGN, 180, "11CHST0000H2ACZP",
            "ATD chest (upper torso), vertical"),
    Channel("head_az", "acceleration", "m/s^2", ACCEL_SIGN, 180, "11HEAD0000H2ACZP",
            "ATD head centre of gravity, vertical"),
    Channel("lumbar_fz", "force", "N", FORCE_SIGN, 180, "11LUSP0000H2FOZP",
            "ATD lumbar load cell (pelvis / lumbar spine interface), axial"),
    Channel("seat_ea_fz", "force", "N", FORCE_SIGN, 180, "10SEAT0000EAFOZP",
            "seat energy-absorber load cell"),
    Channel("seat_stroke", "displacement", "m", STROKE_SIGN, 180, "10SEAT0000EADSZP",
            "seat stroke, wire potentiometer between bucket and tracks"),
    Channel("subfloor_fz_fl", "force", "N", FORCE_SIGN, 180, "10SUBF00FL00FOZP",
            "load cell on top of the front-left subfloor column"),
    Channel("subfloor_fz_fr", "force", "N", FORCE_SIGN, 180, "10SUBF00FR00FOZP",
            "load cell on top of the front-right subfloor column"),
    Channel("subfloor_fz_rl", "force", "N", FORCE_SIGN, 180, "10SUBF00RL00FOZP",
            "load cell on top of the rear-left subfloor column"),
    Channel("subfloor_fz_rr", "force", "N", FORCE_SIGN, 180, "10SUBF00RR00FOZP",
            "load cell on top of the rear-right subfloor column"),
    Channel("subfloor_stroke_front", "displacement", "m", STROKE_SIGN, 180, "10SUBF00FR00DSZP",
            "crush of the front subfloor column pair (floor to carriage)"),
    Channel("subfloor_stroke_rear", "displacement", "m", STROKE_SIGN, 180, "10SUBF00RR00DSZP",
            "crush of the rear subfloor column pair (floor to carriage)"),
]

# Channels of the vertical deceleration tower (VDT) and of the belts (both rigs), and of the
# virtual component tests (a mass dropped on a specimen).
_RIG_ENTRIES = [
    Channel("cushion_az", "acceleration", "m/s^2", ACCEL_SIGN, 180, "11SEAT00CU00ACZP",
            "seat-pad accelerometer between cushion and occupant, vertical"),
    Channel("seat_pan_fz", "force", "N", FORCE_SIGN, 180, "10SEAT000000FOZP",
            "seat-pan load cells (pan on the seat structure), vertical sum"),
    Channel("lumbar_az", "acceleration", "m/s^2", ACCEL_SIGN, 180, "11LUSP0000H3ACZP",
            "ATD lumbar spine, vertical"),
    Channel("shoulder_belt_fz", "force", "N", FORCE_SIGN + " = belt pulls the occupant up", 180,
            "11SEBE0000B3FOZP", "shoulder straps, both: vertical component of their pull on "
            "the upper torso (+ upward on the occupant)"),
    Channel("lap_belt_fz", "force", "N", FORCE_SIGN + " = belt pulls the occupant down", 180,
            "11SEBE0000B6FOZP", "lap belt, both halves: vertical component of its pull on the "
            "pelvis (+ downward on the occupant)"),
    Channel("cushion_stroke", "displacement", "m", "+ as the cushion compresses", 180,
            "11SEAT00CU00DSZP", "cushion deflection (pan to occupant)"),
    Channel("seat_pan_stroke", "displacement", "m", "+ as the pan deflects down", 180,
            "10SEAT000000DSZP", "seat-pan deflection relative to the seat structure"),
    Channel("impactor_az", "acceleration", "m/s^2", ACCEL_SIGN, 180, "10IMPA000000ACZP",
            "drop mass of a component test, vertical"),
    Channel("specimen_fz", "force", "N", FORCE_SIGN, 180, "10SPEC000000FOZP",
            "load cell under the specimen of a component test"),
    Channel("specimen_stroke", "displacement", "m", STROKE_SIGN, 180, "10SPEC000000DSZP",
            "crush of the specimen of a component test"),
]

# Channels a lab may bring in files (head triaxial pack); the drop rig publishes head_az only.
_OPTIONAL = [
    Channel("head_ax", "acceleration", "m/s^2", "+x forward; specific force", 1000,
            "11HEAD0000H2ACXP", "ATD head centre of gravity, longitudinal (not on the drop rig)"),
    Channel("head_ay", "acceleration", "m/s^2", "+y left; specific force", 1000,
            "11HEAD0000H2ACYP", "ATD head centre of gravity, lateral (not on the drop rig)"),
]

# what drop-3m05 records: the drop rig's channels and its belt loads
DROP_RIG_CHANNELS: tuple[str, ...] = tuple(c.id for c in _ENTRIES) + ("shoulder_belt_fz",
                                                                      "lap_belt_fz")
# what the vdt-* scenarios record (the study's VDT channel list, z only)
VDT_CHANNELS: tuple[str, ...] = ("carriage_az", "seat_pan_az", "cushion_az", "seat_pan_fz",
                                 "lumbar_fz", "lumbar_az", "chest_az", "head_az", "pelvis_az",
                                 "shoulder_belt_fz", "lap_belt_fz", "cushion_stroke")
CATALOGUE: dict[str, Channel] = {c.id: c for c in _ENTRIES + _RIG_ENTRIES + _OPTIONAL}
CFC_CLASSES: tuple[int, ...] = (60, 180, 600, 1000)


def channel(channel_id: str) -> Channel:
    """Catalogue entry of ``channel_id``; KeyError naming the channel when it is unknown."""
    try:
        return CATALOGUE[channel_id]
    except KeyError:
        raise KeyError(f"unknown channel {channel_id!r}") from None


def check_channels(channel_ids, what: str = "channels") -> list[str]:
    """The ids as a list if each is in the catalogue; ValueError naming ``what`` otherwise."""
    ids = list(channel_ids)
    unknown = [c for c in ids if c not in CATALOGUE]
    if unknown:
        raise ValueError(f"{what}: unknown channel(s) {', '.join(unknown)}")
    return ids
