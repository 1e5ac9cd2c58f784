//! FMU states: the in-memory copy behind an `fmi2FMUstate` or `fmi3FMUState` and its serialized
//! form, shared by the FMI faces; each face brings its state machine through [`FmiState`].
//!
//! Layout of the serialized form (little endian, no pointers, [`LEN`] bytes):
//!
//! | offset | size | content |
//! |---|---|---|
//! | 0 | 8 | magic `TKSLFMU2` |
//! | 8 | 4 | format version ([`VERSION`] = 5; version 4, without the rows marked v5 and 968 bytes long, version 3, without the rows marked v4 and 504 bytes long, version 2, without the rows marked v3 and 500 bytes long, and version 1, without the rows marked v2 or v3 and 324 bytes long, still decode: preset paper, the `vehicle.*` parameters that differ from paper's counted as set) |
//! | 12 | 4 | total length in bytes ([`LEN`]) |
//! | 16 | 16 | fingerprint of the FMU (FNV-1a 128 of its GUID or instantiation token): blobs of other FMUs are refused |
//! | 32 | 1 | FMI state (code of the face's state machine, [`FmiState`]; FMI 2.0: 1, 2, 4, 8, 16, or 32 and 64 for Model Exchange's event and continuous-time modes) |
//! | 33 | 1 | flags: 1 stop_on_wheel_lift, 2 wheel lifted, 4 extrapolation warned, 8 terminate requested, 16 Model Exchange's held `valid` is false (clear in states written before the flag existed: valid), 32 x[0..24] are a Model Exchange host's continuous states in the order of the FMU's (`structure::STATE_NAMES`; else the model's own state vector, which for the single unit is the same), 64 Model Exchange's held `sliding` is true (clear in states written before the flag existed: not sliding) |
//! | 34 | 1 | mode (FMI enumeration value) |
//! | 35 | 1 | pendulum_source (FMI enumeration value) |
//! | 36 | 1 | liquid model (0 sloshing, 1 rigid) |
//! | 37 | 1 | tank preset (0 custom, 1..5 T1..T5) |
//! | 38 | 1 | v2: vehicle (0 single_unit, 1 tractor_semitrailer; zero in version 1) |
//! | 39 | 1 | v2: compartment_fills (0 common, 1 individual; zero in version 1) |
//! | 40 | 8 x 35 | the configuration's reals, then time, x[0..6], h_next, steer, a_y, fill (IEEE bits) |
//! | 320 | 8 x 22 | v2: fill_1..fill_4, then x[6..24] (the tractor-semitrailer's further states; zero for the single unit) |
//! | 496 | 1 | v3: preset (FMI enumeration value) |
//! | 497 | 1 | v3: reserved, zero |
//! | 498 | 2 | v3: the `vehicle.*` parameters set explicitly (bit i: `plant::TRUCK_FIELDS[i]`) |
//! | 500 | 8 x 57 | v4: the `tractor.*` and `semitrailer.*` parameters in force, in the order of `plant::ARTICULATED_FIELDS` (IEEE bits) |
//! | 956 | 8 | v4: those set explicitly (bit i: `plant::ARTICULATED_FIELDS[i]`) |
//! | 964 | 1 | v5: contact (FMI enumeration value) |
//! | 965 | 1 | v5: tyres (FMI enumeration value) |
//! | 966 | 1 | v5: tyres_per_side.front |
//! | 967 | 1 | v5: tyres_per_side.rear |
//! | 968 | 1 | v5: the wheel-lift model's phase (0 both sides on the ground, 1 pivoting on the right wheels, 2 on the left) |
//! | 969 | 1 | v5: 1 the wheel-lift model's unit has rolled over |
//! | 970 | 2 | v5: reserved, zero |
//! | 972 | 8 | v5: road_friction (IEEE bits) |
//! | 980 | 8 | v5: the landings' impact energy loss so far [J] (IEEE bits) |
//! | 988 | 4 | v5: number of lifts so far |
//! | 992 | 4 | v5: number of landings so far |
//! | 996 | 4 | CRC-32 (IEEE) of the bytes before it (at 964 in version 4, 500 in version 3, 496 in version 2, 320 in version 1) |
//!
//! The wheel-lift model's roll psi and psi' about its outer contact are x[6] and x[7] (the
//! single unit's further states). A state of version 3 or older decodes with the
//! tractor-semitrailer of its preset (none of its parameters set); of version 4 or older with
//! section 5's contact and tyres (bilateral, linear, the default tyre counts).

use super::plant::{
    CompartmentFills, FmuConfig as ModelConfig, FmuInputs as Inputs, PlantState as ModelState,
    VehicleKind, ARTICULATED_FIELDS, N_ARTICULATED_FIELDS,
};
use crate::params::LiquidModel;
use crate::tyre::Tyres;
use crate::vehicle::lift::{Contact, Phase as LiftPhase};
use crate::{Mode, PendulumSource};

pub const MAGIC: [u8; 8] = *b"TKSLFMU2";
pub const VERSION: u32 = 5;
const N_REALS: usize = 57;
/// The reals of version 1 (the single unit's).
const N_REALS_V1: usize = 35;
const REALS_AT: usize = 40;
/// Where version 3's preset and explicitly set `vehicle.*` parameters are.
const PRESET_AT: usize = REALS_AT + 8 * N_REALS;
/// Where version 4's tractor-semitrailer parameters are, and which of them were set.
const ARTICULATED_AT: usize = PRESET_AT + 4;
const ARTICULATED_SET_AT: usize = ARTICULATED_AT + 8 * N_ARTICULATED_FIELDS;
/// Where version 5's wheel-lift configuration and state are.
const LIFT_AT: usize = ARTICULATED_SET_AT + 8;
const CRC_AT: usize = LIFT_AT + 32;
/// Length of a serialized FMU state.
pub const LEN: usize = CRC_AT + 4;
/// Length of a serialized FMU state of version 4.
pub const LEN_V4: usize = LIFT_AT + 4;
/// Length of a serialized FMU state of version 3.
pub const LEN_V3: usize = PRESET_AT + 8;
/// Length of a serialized FMU state of version 2.
pub const LEN_V2: usize = PRESET_AT + 4;
/// Length of a serialized FMU state of version 1.
pub const LEN_V1: usize = REALS_AT + 8 * N_REALS_V1 + 4;

const FLAG_STOP: u8 = 1;
const FLAG_LIFTED: u8 = 2;
const FLAG_WARNED: u8 = 4;
const FLAG_TERMINATE: u8 = 8;
const FLAG_HELD_INVALID: u8 = 16;
const FLAG_ME_STATES: u8 = 32;
const FLAG_HELD_SLIDING: u8 = 64;

/// Where a state of a face's state machine stands in the life of an instance, as far as the
/// version-neutral instance (`crate::fmu::instance`) needs to know.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Instantiated or Initialization Mode: fixed parameters may still be set.
    Setup,
    /// Event Mode (Model Exchange): tunable parameters may be set.
    Event,
    /// Continuous-Time Mode (Model Exchange): only inputs and continuous states change.
    ContinuousTime,
    /// Step Mode and after (Co-Simulation), Terminated, error states.
    Other,
}

/// The state machine of an FMI face: the one byte it occupies in the serialized form, its name in
/// messages, and its [`Phase`].
pub trait FmiState: Copy + PartialEq + std::fmt::Debug {
    fn bit(self) -> u8;
    /// The states an FMU state can hold and restore; `None` for any other byte.
    fn from_bit(b: u8) -> Option<Self>;
    /// The bytes `from_bit` accepts, for the error message ("1, 2, 4, 8, 16").
    const BITS: &'static str;
    /// The name in messages ("stepComplete", "Step Mode").
    fn name(self) -> &'static str;
    /// The states of the machine the version-neutral instance needs to know.
    const INSTANTIATED: Self;
    const INITIALIZATION_MODE: Self;
    const EVENT_MODE: Self;
    const CONTINUOUS_TIME_MODE: Self;
    fn phase(self) -> Phase {
        if self == Self::INSTANTIATED || self == Self::INITIALIZATION_MODE {
            Phase::Setup
        } else if self == Self::EVENT_MODE {
            Phase::Event
        } else if self == Self::CONTINUOUS_TIME_MODE {
            Phase::ContinuousTime
        } else {
            Phase::Other
        }
    }
    /// Whether the state belongs to one interface only (`Some(true)`: Model Exchange).
    fn model_exchange(self) -> Option<bool>;
}

/// Everything an instance needs to continue exactly: FMI state, configuration, model state, flags.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saved<S: FmiState> {
    pub state: S,
    pub config: ModelConfig,
    pub model: ModelState,
    pub stop_on_wheel_lift: bool,
    pub lifted: bool,
    pub warned_extrapolated: bool,
    pub terminate_requested: bool,
    /// Model Exchange: `valid` as of the last event.
    pub held_valid: bool,
    /// Model Exchange: `sliding` as of the last event.
    pub held_sliding: bool,
    /// `model.x` holds a Model Exchange host's continuous states (`super::structure::STATE_NAMES`)
    /// rather than the model's own state vector.
    pub me_states: bool,
    /// A LiquidLoad instance's element (docs/model.md section 10; serialized in its own layout,
    /// `crate::fmu::liquid_load::instance`); None for TankerSlosh.
    pub element: Option<crate::fmu::liquid_load::ElementState>,
}

/// Tag of a live in-memory FMU state (guards fmi2SetFMUstate/fmi2FreeFMUstate and their FMI 3.0
/// twins against foreign pointers).
pub const STATE_TAG: u64 = 0x544b_534c_5354_4154;

/// What an `fmi2FMUstate` (or `fmi3FMUState`) points to.
#[repr(C)]
pub struct BoxedState<S: FmiState> {
    pub tag: u64,
    pub saved: Saved<S>,
}

/// CRC-32 (IEEE 802.3, reflected, as zlib's `crc32`).
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for b in bytes {
        c ^= *b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                (c >> 1) ^ 0xEDB8_8320
            } else {
                c >> 1
            };
        }
    }
    !c
}

fn reals<S: FmiState>(s: &Saved<S>) -> [f64; N_REALS] {
    let c = &s.config;
    let t = &c.truck;
    let m = &s.model;
    [
        c.tank.a,
        c.tank.b,
        c.tank_length,
        c.liquid_density,
        c.slosh_damping_ratio,
        c.speed,
        c.steering_ratio,
        t.sprung_mass,
        t.unsprung_mass,
        t.front_axle_distance,
        t.rear_axle_distance,
        t.roll_inertia,
        t.roll_yaw_inertia,
        t.yaw_inertia,
        t.roll_stiffness,
        t.roll_damping,
        t.sprung_cg_height,
        t.roll_axis_height,
        t.unsprung_cg_height,
        t.track_width,
        t.front_cornering_stiffness,
        t.rear_cornering_stiffness,
        c.solver.tolerance,
        c.solver.max_step,
        m.time,
        m.x[0],
        m.x[1],
        m.x[2],
        m.x[3],
        m.x[4],
        m.x[5],
        m.h_next,
        m.inputs.steer,
        m.inputs.a_y,
        m.inputs.fill,
        m.inputs.fills[0],
        m.inputs.fills[1],
        m.inputs.fills[2],
        m.inputs.fills[3],
        m.x[6],
        m.x[7],
        m.x[8],
        m.x[9],
        m.x[10],
        m.x[11],
        m.x[12],
        m.x[13],
        m.x[14],
        m.x[15],
        m.x[16],
        m.x[17],
        m.x[18],
        m.x[19],
        m.x[20],
        m.x[21],
        m.x[22],
        m.x[23],
    ]
}

/// Sets the fields of the first `r.len()` reals (version 1: 35, version 2: all).
fn set_reals(r: &[f64], c: &mut ModelConfig, m: &mut ModelState) {
    let t = &mut c.model.truck;
    let [x0, x1, x2, x3, x4, x5, x6, x7, x8, x9, x10, x11, x12, x13, x14, x15, x16, x17, x18, x19, x20, x21, x22, x23] =
        &mut m.x;
    let [f1, f2, f3, f4] = &mut m.inputs.fills;
    let fields: [&mut f64; N_REALS] = [
        &mut c.model.tank.a,
        &mut c.model.tank.b,
        &mut c.model.tank_length,
        &mut c.model.liquid_density,
        &mut c.model.slosh_damping_ratio,
        &mut c.model.speed,
        &mut c.model.steering_ratio,
        &mut t.sprung_mass,
        &mut t.unsprung_mass,
        &mut t.front_axle_distance,
        &mut t.rear_axle_distance,
        &mut t.roll_inertia,
        &mut t.roll_yaw_inertia,
        &mut t.yaw_inertia,
        &mut t.roll_stiffness,
        &mut t.roll_damping,
        &mut t.sprung_cg_height,
        &mut t.roll_axis_height,
        &mut t.unsprung_cg_height,
        &mut t.track_width,
        &mut t.front_cornering_stiffness,
        &mut t.rear_cornering_stiffness,
        &mut c.model.solver.tolerance,
        &mut c.model.solver.max_step,
        &mut m.time,
        x0,
        x1,
        x2,
        x3,
        x4,
        x5,
        &mut m.h_next,
        &mut m.inputs.unit.steer,
        &mut m.inputs.unit.a_y,
        &mut m.inputs.unit.fill,
        f1,
        f2,
        f3,
        f4,
        x6,
        x7,
        x8,
        x9,
        x10,
        x11,
        x12,
        x13,
        x14,
        x15,
        x16,
        x17,
        x18,
        x19,
        x20,
        x21,
        x22,
        x23,
    ];
    for (f, v) in fields.into_iter().zip(r.iter()) {
        *f = *v;
    }
}

const fn liquid_code(l: LiquidModel) -> u8 {
    match l {
        LiquidModel::Sloshing => 0,
        LiquidModel::Rigid => 1,
    }
}

/// Writes `s` into `out[..LEN]`.
pub fn encode<S: FmiState>(s: &Saved<S>, fingerprint: u128, out: &mut [u8; LEN]) {
    out.fill(0);
    out[0..8].copy_from_slice(&MAGIC);
    out[8..12].copy_from_slice(&VERSION.to_le_bytes());
    out[12..16].copy_from_slice(&(LEN as u32).to_le_bytes());
    out[16..32].copy_from_slice(&fingerprint.to_le_bytes());
    out[32] = s.state.bit();
    out[33] = (s.stop_on_wheel_lift as u8 * FLAG_STOP)
        | (s.lifted as u8 * FLAG_LIFTED)
        | (s.warned_extrapolated as u8 * FLAG_WARNED)
        | (s.terminate_requested as u8 * FLAG_TERMINATE)
        | (!s.held_valid as u8 * FLAG_HELD_INVALID)
        | (s.me_states as u8 * FLAG_ME_STATES)
        | (s.held_sliding as u8 * FLAG_HELD_SLIDING);
    out[34] = s.config.mode.code() as u8;
    out[35] = s.config.pendulum_source.code() as u8;
    out[36] = liquid_code(s.config.liquid);
    out[37] = s.config.tank_preset.map_or(0, |t| t.code() as u8);
    out[38] = (s.config.vehicle.code() - 1) as u8;
    out[39] = (s.config.compartment_fills.code() - 1) as u8;
    for (i, v) in reals(s).iter().enumerate() {
        let at = REALS_AT + 8 * i;
        out[at..at + 8].copy_from_slice(&v.to_bits().to_le_bytes());
    }
    out[PRESET_AT] = s.config.preset.code() as u8;
    out[PRESET_AT + 2..PRESET_AT + 4].copy_from_slice(&s.config.vehicle_set.to_le_bytes());
    for (i, f) in ARTICULATED_FIELDS.iter().enumerate() {
        let at = ARTICULATED_AT + 8 * i;
        out[at..at + 8].copy_from_slice(&f.get(&s.config.articulated).to_bits().to_le_bytes());
    }
    out[ARTICULATED_SET_AT..LIFT_AT].copy_from_slice(&s.config.articulated_set.to_le_bytes());
    let (lc, lr) = (&s.config.lift, &s.model.lift);
    out[LIFT_AT] = lc.contact.code() as u8;
    out[LIFT_AT + 1] = lc.tyres.code() as u8;
    out[LIFT_AT + 2] = lc.tyres_per_side.front as u8;
    out[LIFT_AT + 3] = lc.tyres_per_side.rear as u8;
    out[LIFT_AT + 4] = match lr.phase {
        LiftPhase::Contact => 0,
        LiftPhase::Pivot(1) => 1,
        LiftPhase::Pivot(_) => 2,
    };
    out[LIFT_AT + 5] = u8::from(lr.rolled_over);
    out[LIFT_AT + 8..LIFT_AT + 16].copy_from_slice(&lc.road_friction.to_bits().to_le_bytes());
    out[LIFT_AT + 16..LIFT_AT + 24].copy_from_slice(&lr.impact_energy_loss.to_bits().to_le_bytes());
    out[LIFT_AT + 24..LIFT_AT + 28].copy_from_slice(&lr.lifts.to_le_bytes());
    out[LIFT_AT + 28..LIFT_AT + 32].copy_from_slice(&lr.landings.to_le_bytes());
    let crc = crc32(&out[..CRC_AT]);
    out[CRC_AT..LEN].copy_from_slice(&crc.to_le_bytes());
}

/// Why a byte vector was refused; `Display` names the field, the value and the limit.
#[derive(Debug, Clone, PartialEq)]
pub struct DecodeError {
    pub field: &'static str,
    pub value: String,
    pub limit: String,
}

impl std::fmt::Display for DecodeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "serialized state {} = {} is invalid: {}",
            self.field, self.value, self.limit
        )
    }
}

fn refuse(field: &'static str, value: impl ToString, limit: impl Into<String>) -> DecodeError {
    DecodeError {
        field,
        value: value.to_string(),
        limit: limit.into(),
    }
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}

/// Reads a serialized state made by this FMU (same fingerprint). Structural checks only; the values
/// are validated again by the core when they are applied.
pub fn decode<S: FmiState>(b: &[u8], fingerprint: u128) -> Result<Saved<S>, DecodeError> {
    if b.len() < 16 {
        return Err(refuse("size", b.len(), format!("must be {LEN} bytes")));
    }
    if b[0..8] != MAGIC {
        return Err(refuse(
            "magic",
            format!("{:02x?}", &b[0..8]),
            "must be \"TKSLFMU2\" (not a TankerSlosh FMU state)",
        ));
    }
    let version = u32_at(b, 8);
    let (n_reals, want_len) = match version {
        1 => (N_REALS_V1, LEN_V1),
        2 => (N_REALS, LEN_V2),
        3 => (N_REALS, LEN_V3),
        4 => (N_REALS, LEN_V4),
        VERSION => (N_REALS, LEN),
        _ => {
            return Err(refuse(
                "version",
                version,
                format!("must be {VERSION} (or 4, 3, 2, 1)"),
            ))
        }
    };
    let len = u32_at(b, 12) as usize;
    if len != want_len || b.len() != want_len {
        return Err(refuse(
            "length",
            format!("{len} (buffer {} bytes)", b.len()),
            format!("must be {want_len} (version {version})"),
        ));
    }
    let crc_at = want_len - 4;
    let crc = u32_at(b, crc_at);
    let want = crc32(&b[..crc_at]);
    if crc != want {
        return Err(refuse(
            "checksum",
            format!("{crc:#010x}"),
            format!("must be {want:#010x} (corrupt data)"),
        ));
    }
    let fp = u128::from_le_bytes(b[16..32].try_into().expect("16 bytes"));
    if fp != fingerprint {
        return Err(refuse(
            "fingerprint",
            format!("{fp:032x}"),
            "must match this FMU's GUID (state of another FMU)",
        ));
    }
    let state = S::from_bit(b[32])
        .ok_or_else(|| refuse("FMI state", b[32], format!("must be one of {}", S::BITS)))?;
    let flags = b[33];
    if flags
        & !(FLAG_STOP
            | FLAG_LIFTED
            | FLAG_WARNED
            | FLAG_TERMINATE
            | FLAG_HELD_INVALID
            | FLAG_ME_STATES
            | FLAG_HELD_SLIDING)
        != 0
    {
        return Err(refuse(
            "flags",
            flags,
            "must use bits 1, 2, 4, 8, 16, 32, 64 only",
        ));
    }
    let mode = Mode::from_code(b[34] as i32)
        .ok_or_else(|| refuse("mode", b[34], "must be a Mode value"))?;
    let source = PendulumSource::from_code(b[35] as i32)
        .ok_or_else(|| refuse("pendulum_source", b[35], "must be a PendulumSource value"))?;
    let liquid = match b[36] {
        0 => LiquidModel::Sloshing,
        1 => LiquidModel::Rigid,
        v => return Err(refuse("liquid", v, "must be 0 or 1")),
    };
    let tank_preset = match b[37] {
        0 => None,
        v => Some(
            crate::TankPreset::from_code(v as i32)
                .ok_or_else(|| refuse("tank", v, "must be 0 (custom) or 1..5 (T1..T5)"))?,
        ),
    };
    let vehicle = VehicleKind::from_code(b[38] as i32 + 1).ok_or_else(|| {
        refuse(
            "vehicle",
            b[38],
            "must be 0 (single_unit) or 1 (tractor_semitrailer)",
        )
    })?;
    let compartment_fills = CompartmentFills::from_code(b[39] as i32 + 1).ok_or_else(|| {
        refuse(
            "compartment_fills",
            b[39],
            "must be 0 (common) or 1 (individual)",
        )
    })?;
    let mut r = [0.0; N_REALS];
    for (i, v) in r.iter_mut().take(n_reals).enumerate() {
        let at = REALS_AT + 8 * i;
        *v = f64::from_bits(u64::from_le_bytes(
            b[at..at + 8].try_into().expect("8 bytes"),
        ));
    }
    let mut config = ModelConfig {
        model: crate::params::ModelConfig {
            mode,
            pendulum_source: source,
            liquid,
            tank_preset,
            ..Default::default()
        },
        vehicle,
        compartment_fills,
        ..Default::default()
    };
    let mut model = ModelState {
        time: 0.0,
        x: [0.0; super::plant::NX],
        h_next: 0.0,
        inputs: Inputs::default(),
        lift: Default::default(),
    };
    set_reals(&r[..n_reals], &mut config, &mut model);
    if version >= 3 {
        config.preset = crate::params::Preset::from_code(b[PRESET_AT] as i32)
            .ok_or_else(|| refuse("preset", b[PRESET_AT], "must be a Preset value"))?;
        let set = u16::from_le_bytes([b[PRESET_AT + 2], b[PRESET_AT + 3]]);
        let all = (1u16 << super::plant::TRUCK_FIELDS.len()) - 1;
        if set & !all != 0 || b[PRESET_AT + 1] != 0 {
            return Err(refuse(
                "vehicle parameters set",
                format!("{set:#06x} (reserved byte {})", b[PRESET_AT + 1]),
                format!("must use bits {all:#06x} only, reserved byte 0"),
            ));
        }
        config.vehicle_set = set;
    } else {
        // Before version 3 the preset was paper: a `vehicle.*` value other than paper's was set.
        let paper = crate::params::TruckParams::default();
        for (i, f) in super::plant::TRUCK_FIELDS.iter().enumerate() {
            if (f.get)(&config.model.truck).to_bits() != (f.get)(&paper).to_bits() {
                config.vehicle_set |= 1 << i;
            }
        }
    }
    if version >= 4 {
        let set = u64::from_le_bytes(b[ARTICULATED_SET_AT..LIFT_AT].try_into().expect("8 bytes"));
        let all = (1u64 << N_ARTICULATED_FIELDS) - 1;
        if set & !all != 0 {
            return Err(refuse(
                "tractor-semitrailer parameters set",
                format!("{set:#018x}"),
                format!("must use bits {all:#018x} only"),
            ));
        }
        config.articulated_set = set;
        for i in 0..N_ARTICULATED_FIELDS {
            let at = ARTICULATED_AT + 8 * i;
            let v = f64::from_bits(u64::from_le_bytes(
                b[at..at + 8].try_into().expect("8 bytes"),
            ));
            config.set_articulated_field(i, v);
        }
        // Only the rows marked set were set; the others follow the preset and the roll plane.
        config.articulated_set = set;
        config.set_preset(config.preset);
    } else {
        // Before version 4 the tractor-semitrailer was its preset's.
        config.set_preset(config.preset);
    }
    if version >= 5 {
        let lift = &mut config.lift;
        lift.contact = Contact::from_code(b[LIFT_AT] as i32)
            .ok_or_else(|| refuse("contact", b[LIFT_AT], "must be a Contact value"))?;
        lift.tyres = Tyres::from_code(b[LIFT_AT + 1] as i32)
            .ok_or_else(|| refuse("tyres", b[LIFT_AT + 1], "must be a Tyres value"))?;
        lift.tyres_per_side.front = b[LIFT_AT + 2] as u32;
        lift.tyres_per_side.rear = b[LIFT_AT + 3] as u32;
        let f64_at = |at: usize| {
            f64::from_bits(u64::from_le_bytes(
                b[at..at + 8].try_into().expect("8 bytes"),
            ))
        };
        let u32_at = |at: usize| u32::from_le_bytes(b[at..at + 4].try_into().expect("4 bytes"));
        lift.road_friction = f64_at(LIFT_AT + 8);
        lift.validate().map_err(|e| {
            refuse(
                "wheel-lift option",
                format!("{} = {}", e.name, crate::params::Num(e.value)),
                e.limit,
            )
        })?;
        let r = &mut model.lift;
        r.phase = match b[LIFT_AT + 4] {
            0 => LiftPhase::Contact,
            1 => LiftPhase::Pivot(1),
            2 => LiftPhase::Pivot(-1),
            v => {
                return Err(refuse(
                    "lift phase",
                    v,
                    "must be 0 (contact), 1 (right) or 2 (left)",
                ))
            }
        };
        r.rolled_over = match b[LIFT_AT + 5] {
            0 => false,
            1 => true,
            v => return Err(refuse("rolled_over", v, "must be 0 or 1")),
        };
        if b[LIFT_AT + 6] != 0 || b[LIFT_AT + 7] != 0 {
            return Err(refuse(
                "wheel-lift reserved bytes",
                format!("{:?}", &b[LIFT_AT + 6..LIFT_AT + 8]),
                "must be zero",
            ));
        }
        r.impact_energy_loss = f64_at(LIFT_AT + 16);
        r.lifts = u32_at(LIFT_AT + 24);
        r.landings = u32_at(LIFT_AT + 28);
    }
    if version == 1 {
        // Version 1 knew one fill: every compartment's input starts at it.
        model.inputs.fills = [model.inputs.unit.fill; 4];
    }
    Ok(Saved {
        state,
        config,
        model,
        stop_on_wheel_lift: flags & FLAG_STOP != 0,
        lifted: flags & FLAG_LIFTED != 0,
        warned_extrapolated: flags & FLAG_WARNED != 0,
        terminate_requested: flags & FLAG_TERMINATE != 0,
        held_valid: flags & FLAG_HELD_INVALID == 0,
        me_states: flags & FLAG_ME_STATES != 0,
        held_sliding: flags & FLAG_HELD_SLIDING != 0,
        element: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }
}
