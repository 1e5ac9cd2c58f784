//! The LiquidLoad paths of the version-neutral instance (`crate::fmu::instance::Core`, docs/model.md
//! sections 10 and 13): what differs from TankerSlosh's (the table's slots, the element's step,
//! its 24 Model Exchange states, its exact directional derivatives and its FMU state); the state
//! machine, logging, value-reference and settability checks and the error messages are the
//! instance's own. A refused value gives fmi2Error/fmi3Error naming the variable, the value and
//! the limit, and the element keeps its last good state.

use std::fmt::Write;

use super::variables::variable;
use super::{
    join, split, Element, ElementState, LoadFmuConfig, N_PENDULUM_STATES, N_STATES, N_VALUES,
    OUTPUT_NAMES,
};
use crate::fmu::directional::DirectionalArgs;
use crate::fmu::instance::{extra, Assignments, Core, Extra, Face, MeCache, MsgBuf, Status};
use crate::fmu::serialize::{crc32, FmiState, Saved};
use crate::fmu::variables::{Causality, EnumType, Slot, Type, Variable};
use crate::liquid::{LoadSnapshot, MAX_BAYS, MAX_COMPARTMENTS, SURGE_MODES, SURGE_STATES};
use crate::params::Num;
use crate::params::ParamError;

impl MeCache {
    /// The time and states of a LiquidLoad element (its 24 states).
    pub fn of_element(e: &Element) -> Self {
        let mut x = [0.0; crate::fmu::structure::N_STATES];
        x[..N_STATES].copy_from_slice(&e.me_state());
        Self {
            time: e.time(),
            x,
            synced: true,
            derivatives: None,
        }
    }

    /// The host's LiquidLoad states.
    pub fn load_x(&self) -> [f64; N_STATES] {
        self.x[..N_STATES].try_into().expect("24 states")
    }
}

impl<F: Face> Core<F> {
    fn element(&self) -> &Element {
        self.element.as_deref().expect("a LiquidLoad instance")
    }

    fn element_mut(&mut self) -> &mut Element {
        self.element.as_deref_mut().expect("a LiquidLoad instance")
    }

    /// The Real values of `vrs` (LiquidLoad).
    pub(crate) fn load_get_real(&mut self, fname: &str, vrs: &[u32], out: &mut [f64]) -> Status {
        if let Err(s) = self.me_sync(fname) {
            return s;
        }
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            if extra::<F>(*r) == Some(Extra::Time) {
                *o = if self.model_exchange {
                    self.me.time
                } else {
                    self.element().time()
                };
                continue;
            }
            let v = match self.row(fname, F::family(Type::Real), *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let e = self.element();
            *o = match v.slot {
                Slot::LoadOutput(i) => e.output(i),
                Slot::Payload(j) => e.payload(j),
                Slot::Derivative(i) => e.me_rhs(&e.me_state())[i],
                // Model Exchange: the host's value of the state; else the element's.
                Slot::State(i) if self.model_exchange => self.me.x[i],
                Slot::State(i) => e.me_state()[i],
                Slot::LoadParam(get, _) => get(e.config()),
                Slot::LoadInput(get, _) => get(&e.inputs()),
                _ => f64::NAN,
            };
        }
        Status::Ok
    }

    /// Sets Real parameters and inputs as one change (LiquidLoad).
    pub(crate) fn load_set_real(&mut self, fname: &str, vrs: &[u32], vals: &[f64]) -> Status {
        let mut cfg: Option<LoadFmuConfig> = None;
        let mut inp = self.element().inputs();
        for (r, x) in vrs.iter().zip(vals) {
            if extra::<F>(*r) == Some(Extra::Time) {
                return self.refuse(format_args!("{fname}: time is invalid to set: it is the independent variable (advanced by {}DoStep or set by {}SetTime)", F::PREFIX, F::PREFIX));
            }
            let v = match self.row(fname, F::family(Type::Real), *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.settable(fname, v) {
                return s;
            }
            if !x.is_finite() {
                return self.error(format_args!(
                    "{fname}: {}",
                    ParamError::new(v.name, *x, "must be finite")
                ));
            }
            match v.slot {
                Slot::LoadParam(_, set) => set(cfg.get_or_insert(*self.element().config()), *x),
                Slot::LoadInput(_, set) => set(&mut inp, *x),
                _ => {}
            }
        }
        self.load_commit(
            fname,
            cfg,
            inp,
            &Assignments::of(super::variables::VARIABLES, vrs, vals),
        )
    }

    /// The Integer and Enumeration values of `vrs` (LiquidLoad), of the face's family `fam`.
    pub(crate) fn load_get_integer<T: From<i32>>(
        &mut self,
        fname: &str,
        fam: &str,
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.row(fname, fam, *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let c = self.element().config();
            *o = T::from(match v.slot {
                Slot::LoadEnum(t) => c.code(t),
                Slot::Compartments => c.load.compartments as i32,
                Slot::Baffles => c.load.baffles_per_compartment as i32,
                _ => 0,
            });
        }
        Status::Ok
    }

    /// Sets parameters of one type as one change (LiquidLoad): each value's row is looked up and
    /// must be settable now, `apply` folds it into the configuration or refuses it, and the new
    /// configuration is committed with the inputs (nothing changes on a refusal).
    fn load_set_config<T: Copy + Into<i64> + std::fmt::Display>(
        &mut self,
        fname: &str,
        fam: &str,
        vrs: &[u32],
        vals: &[T],
        apply: impl Fn(&Self, &mut LoadFmuConfig, &Variable, &T) -> Result<(), Status>,
    ) -> Status {
        let mut cfg = *self.element().config();
        for (r, x) in vrs.iter().zip(vals) {
            let v = match self.row(fname, fam, *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self
                .settable(fname, v)
                .and_then(|()| apply(self, &mut cfg, v, x))
            {
                return s;
            }
        }
        let inp = self.element().inputs();
        self.load_commit(
            fname,
            Some(cfg),
            inp,
            &Assignments::of(super::variables::VARIABLES, vrs, vals),
        )
    }

    /// Sets Integer and Enumeration parameters as one change (LiquidLoad).
    pub(crate) fn load_set_integer<T: Copy + Into<i64> + std::fmt::Display>(
        &mut self,
        fname: &str,
        fam: &str,
        vrs: &[u32],
        vals: &[T],
    ) -> Status {
        self.load_set_config(fname, fam, vrs, vals, |me, cfg, v, x| {
            let code = i32::try_from((*x).into()).unwrap_or(i32::MIN);
            match v.slot {
                Slot::Compartments if code == 1 || code == MAX_COMPARTMENTS as i32 => {
                    cfg.load.compartments = code as usize
                }
                Slot::Compartments => {
                    return Err(me.error(format_args!(
                        "{fname}: compartments = {x} is invalid: must be 1 or {MAX_COMPARTMENTS}"
                    )))
                }
                Slot::Baffles if (0..MAX_BAYS as i32).contains(&code) => {
                    cfg.load.baffles_per_compartment = code as usize
                }
                Slot::Baffles => {
                    return Err(me.error(format_args!(
                        "{fname}: baffles_per_compartment = {x} is invalid: must be 0 to {}",
                        MAX_BAYS - 1
                    )))
                }
                Slot::LoadEnum(t) if !cfg.set_code(t, code) => {
                    return Err(me.bad_item(fname, v.name, t, x))
                }
                _ => {}
            }
            Ok(())
        })
    }

    /// The Boolean values of `vrs` (LiquidLoad: the parameter `longitudinal_slosh`, the output
    /// `valid`).
    pub(crate) fn load_get_boolean<T: From<bool>>(
        &mut self,
        fname: &str,
        fam: &str,
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.row(fname, fam, *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            *o = T::from(match v.slot {
                Slot::LongitudinalSlosh => self.element().config().load.longitudinal_slosh,
                // Model Exchange: a discrete output changes only at events.
                Slot::LoadValid if self.model_exchange => self.held_valid,
                Slot::LoadValid => self.element().model().outputs().valid(),
                _ => false,
            });
        }
        Status::Ok
    }

    /// Sets Boolean parameters as one change (LiquidLoad): 0 is false, anything else true.
    pub(crate) fn load_set_boolean<T: Copy + Into<i64> + std::fmt::Display>(
        &mut self,
        fname: &str,
        fam: &str,
        vrs: &[u32],
        vals: &[T],
    ) -> Status {
        self.load_set_config(fname, fam, vrs, vals, |_, cfg, v, x| {
            if let Slot::LongitudinalSlosh = v.slot {
                cfg.load.longitudinal_slosh = (*x).into() != 0;
            }
            Ok(())
        })
    }

    /// Error: `x` is no item of the Enumeration `t`.
    fn bad_item(&self, fname: &str, name: &str, t: EnumType, x: &dyn std::fmt::Display) -> Status {
        let mut allowed = MsgBuf::new();
        for (i, it) in t.items().enumerate() {
            let sep = if i > 0 { ", " } else { "" };
            let _ = write!(allowed, "{sep}{} ({})", it.value, it.name);
        }
        self.error(format_args!(
            "{fname}: {name} = {x} is invalid: must be one of {}",
            allowed.as_str()
        ))
    }

    /// Validates and applies a new configuration and inputs at once; nothing changes on error.
    fn load_commit(
        &mut self,
        fname: &str,
        cfg: Option<LoadFmuConfig>,
        inp: super::LoadFmuInputs,
        what: &dyn std::fmt::Display,
    ) -> Status {
        if let Some(c) = &cfg {
            if let Err(e) = c.load.validate() {
                return self.error(format_args!("{fname}: {e}"));
            }
        }
        if let Err(e) = inp.validate() {
            return self.error(format_args!("{fname}: {e}"));
        }
        let e = self.element_mut();
        let result = match cfg {
            None => e.set_inputs(&inp),
            Some(c) => e.set_config_and_inputs(c, inp),
        };
        match result {
            Ok(()) => {
                self.me.derivatives = None;
                Status::Ok
            }
            Err(e) => self.refused(fname, e, what),
        }
    }

    // ---- Model Exchange --------------------------------------------------------------------

    /// Sets the element to the host's time and states.
    pub(crate) fn load_sync(&mut self, fname: &str) -> Result<(), Status> {
        let (time, x) = (self.me.time, self.me.load_x());
        if let Err(e) = self.element_mut().set_me_state(time, &x) {
            return Err(self.error(format_args!(
                "{fname}: at t = {} s with the continuous states {x:?}: {e}",
                Num(time)
            )));
        }
        self.me.synced = true;
        Ok(())
    }

    /// The derivatives at the host's states.
    pub(crate) fn load_derivatives(&self) -> [f64; N_STATES] {
        let e = self.element();
        if self.me.synced {
            e.me_rhs(&e.me_state())
        } else {
            e.me_rhs(&self.me.load_x())
        }
    }

    // ---- directional derivatives ------------------------------------------------------------

    /// dvUnknown = J dvKnown (LiquidLoad): exact for the states and the kinematic inputs
    /// (`crate::liquid::LiquidLoad::directional_derivative`, dual numbers); a fourth-order central
    /// difference for the fills ([`Element::fill_sensitivity`]).
    pub(crate) fn load_directional(
        &mut self,
        names: &DirectionalArgs,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        out: &mut [f64],
    ) -> Status {
        let (fname, kn, un) = (names.fname, names.knowns, names.unknowns);
        if let Err(s) = self.me_sync(fname) {
            return s;
        }
        let mut dx = crate::liquid::LoadState::zeros();
        let mut dm = [0.0; SURGE_MODES];
        let mut dk = [0.0; 9];
        let mut dfill = [0.0; 1 + MAX_COMPARTMENTS];
        for (i, (r, d)) in knowns.iter().zip(dv_known).enumerate() {
            let state = super::structure::state_index(*r);
            match (variable(*r).map(|v| v.slot), state) {
                (_, Some(s)) if s < N_PENDULUM_STATES => dx[s] += d,
                (_, Some(s)) => dm[s - N_PENDULUM_STATES] += d,
                (Some(Slot::LoadInput(..)), _) if *r < 9 => dk[*r as usize] += d,
                (Some(Slot::LoadInput(..)), _) => dfill[*r as usize - 9] += d,
                _ => {
                    return self.error(format_args!(
                    "{fname}: {kn}[{i}] = {r} is invalid: must be a continuous state or an input"
                ))
                }
            }
        }
        for (i, r) in unknowns.iter().enumerate() {
            let ok = matches!(
                variable(*r).map(|v| (v.slot, v.causality)),
                Some((Slot::Derivative(_), _)) | Some((Slot::LoadOutput(_), Causality::Output))
            );
            if !ok {
                return self.error(format_args!(
                    "{fname}: {un}[{i}] = {r} is invalid: must be a state derivative or an output"
                ));
            }
        }
        let e = self.element();
        let xs = if self.model_exchange {
            self.me.load_x()
        } else {
            e.me_state()
        };
        let (x, m) = split(&xs);
        let (d_der, d_surge, d_wrench) = e
            .model()
            .directional_derivative_with_surge(&x, &dx, &m, &dm, &dk);
        // [24 derivatives, 26 outputs]: the wrench and the states' rows exact, the frequencies 0.
        let mut d = [0.0; N_VALUES];
        d[..N_STATES].copy_from_slice(&join(&d_der, &d_surge));
        d[N_STATES..N_STATES + 6].copy_from_slice(&d_wrench);
        for k in 0..MAX_COMPARTMENTS {
            d[N_STATES + 6 + k] = dx[2 * k];
            d[N_STATES + 10 + k] = dx[2 * k + 1];
            d[N_STATES + 22 + k] = dm[4 * k];
        }
        debug_assert_eq!(OUTPUT_NAMES[22], "surge_displacement_1");
        for (j, w) in dfill.iter().enumerate() {
            if *w == 0.0 {
                continue;
            }
            match e.fill_sensitivity(j.checked_sub(1), &xs) {
                Ok(s) => {
                    for (a, b) in d.iter_mut().zip(s) {
                        *a += w * b;
                    }
                }
                Err(err) => {
                    return self.error(format_args!(
                        "{fname}: difference quotient of the fill: {err}"
                    ))
                }
            }
        }
        for (r, o) in unknowns.iter().zip(out.iter_mut()) {
            *o = match variable(*r).map(|v| v.slot) {
                Some(Slot::Derivative(i)) => d[i],
                Some(Slot::LoadOutput(k)) => d[N_STATES + k],
                _ => 0.0,
            };
        }
        Status::Ok
    }

    // ---- FMU states --------------------------------------------------------------------------

    /// The element's part of a saved state (Model Exchange: the host's time and states).
    pub(crate) fn load_save(&self) -> ElementState {
        let mut s = self.element().save();
        if self.model_exchange {
            let (x, m) = split(&self.me.load_x());
            s.snapshot.time = self.me.time;
            s.snapshot.x = x.as_slice().try_into().expect("8 states");
            s.snapshot.surge = self.element().model().surge_states_of(&m);
            s.me_surge = m;
        }
        s
    }

    /// Restores the element of a saved state; nothing changes on error.
    pub(crate) fn load_restore(
        &mut self,
        fname: &str,
        s: &ElementState,
        me_states: bool,
    ) -> Status {
        match Element::restored(s) {
            Ok(e) => {
                self.me = if me_states {
                    let mut m = MeCache::of_element(&e);
                    let x = crate::liquid::LoadState::from(s.snapshot.x);
                    m.x[..N_STATES].copy_from_slice(&join(&x, &s.me_surge));
                    m.time = s.snapshot.time;
                    m
                } else {
                    MeCache::of_element(&e)
                };
                self.element = Some(Box::new(e));
                Status::Ok
            }
            Err(e) => self.error(format_args!("{fname}: {e}")),
        }
    }
}

// ---- serialized form ---------------------------------------------------------------------------
//
// A LiquidLoad FMU state serialized (little endian, [`LOAD_LEN`] bytes): magic `TKSLLOAD`,
// version 2 (u32), length (u32), the fingerprint (16 bytes), the FMI state byte, flags (1
// terminate requested, 2 Model Exchange host states, 4 longitudinal_slosh, 8 Model Exchange's
// `valid` held false), load_mode,
// pendulum_source, tank, compartment_fills, compartments, baffles_per_compartment (one byte
// each), then the reals (IEEE bits): origin (3), a, b, tank_length, liquid_density,
// slosh_damping_ratio, solver.tolerance, solver.max_step, the kinematic inputs (9), fill,
// fill_1..fill_4, time, x (8), h_next, longitudinal_damping_ratio, the surge states (u, u' of
// every bay, `crate::liquid::SURGE_STATES`), the surge coordinates of Model Exchange's host
// (`crate::liquid::SURGE_MODES`); the CRC-32 of the bytes before it in the last 4 bytes.
// Version 1 (before longitudinal slosh, TankerSlosh's length, no surge) is refused by name.

const LOAD_MAGIC: [u8; 8] = *b"TKSLLOAD";
const LOAD_VERSION: u32 = 2;
const REALS_AT: usize = 40;
const N_REALS: usize = 35 + SURGE_STATES + SURGE_MODES;
/// Length of a serialized LiquidLoad state.
pub const LOAD_LEN: usize = REALS_AT + 8 * N_REALS + 4;
const FLAG_TERMINATE: u8 = 1;
const FLAG_ME_STATES: u8 = 2;
const FLAG_LONGITUDINAL: u8 = 4;
/// Model Exchange's `valid` as of the last event was false (a state without the bit, as written
/// before the output existed, holds true).
const FLAG_HELD_INVALID: u8 = 8;

/// The reals of a saved element, in the order of the layout.
fn reals(s: &ElementState) -> [f64; N_REALS] {
    let (c, u, n) = (&s.config.load, &s.inputs, &s.snapshot);
    let mut r = Vec::with_capacity(N_REALS);
    r.extend(c.origin);
    r.extend([c.tank.a, c.tank.b, c.tank_length, c.liquid_density]);
    r.extend([c.slosh_damping_ratio, c.solver.tolerance, c.solver.max_step]);
    r.extend(u.kinematics);
    r.push(u.fill);
    r.extend(u.fills);
    r.push(n.time);
    r.extend(n.x);
    r.push(n.h_next);
    r.push(c.longitudinal_damping_ratio);
    r.extend(n.surge);
    r.extend(s.me_surge);
    r.try_into().expect("the layout's reals")
}

/// Encodes a LiquidLoad state (`s.element` is Some) into `out` ([`LOAD_LEN`] bytes).
pub fn encode<S: FmiState>(s: &Saved<S>, e: &ElementState, fingerprint: u128, out: &mut [u8]) {
    let out = &mut out[..LOAD_LEN];
    out.fill(0);
    out[0..8].copy_from_slice(&LOAD_MAGIC);
    out[8..12].copy_from_slice(&LOAD_VERSION.to_le_bytes());
    out[12..16].copy_from_slice(&(LOAD_LEN as u32).to_le_bytes());
    out[16..32].copy_from_slice(&fingerprint.to_le_bytes());
    out[32] = s.state.bit();
    let c = &e.config;
    out[33] = (u8::from(s.terminate_requested) * FLAG_TERMINATE)
        | (u8::from(s.me_states) * FLAG_ME_STATES)
        | (u8::from(c.load.longitudinal_slosh) * FLAG_LONGITUDINAL)
        | (u8::from(!s.held_valid) * FLAG_HELD_INVALID);
    out[34] = c.code(EnumType::LoadMode) as u8;
    out[35] = c.code(EnumType::PendulumSource) as u8;
    out[36] = c.code(EnumType::Tank) as u8;
    out[37] = c.code(EnumType::CompartmentFills) as u8;
    out[38] = c.load.compartments as u8;
    out[39] = c.load.baffles_per_compartment as u8;
    for (i, v) in reals(e).iter().enumerate() {
        out[REALS_AT + 8 * i..REALS_AT + 8 * i + 8].copy_from_slice(&v.to_bits().to_le_bytes());
    }
    let crc = crc32(&out[..LOAD_LEN - 4]);
    out[LOAD_LEN - 4..].copy_from_slice(&crc.to_le_bytes());
}

/// Decodes a LiquidLoad state into `base` (TankerSlosh's fields keep `base`'s values); the
/// message of the first check that fails.
pub fn decode<S: FmiState>(
    b: &[u8],
    fingerprint: u128,
    base: Saved<S>,
) -> Result<Saved<S>, String> {
    if b.len() >= 16 && b[0..8] == LOAD_MAGIC {
        let word = |at: usize| u32::from_le_bytes(b[at..at + 4].try_into().expect("4 bytes"));
        if word(8) != LOAD_VERSION {
            return Err(format!(
                "format version = {} is invalid: must be {LOAD_VERSION} (version 1 is a state of a \
                 build before longitudinal slosh, without the surge states: it cannot restore this \
                 FMU bit for bit)",
                word(8)
            ));
        }
    }
    if b.len() != LOAD_LEN {
        return Err(format!(
            "size = {} is invalid: must be {LOAD_LEN} (a LiquidLoad state)",
            b.len()
        ));
    }
    if b[0..8] != LOAD_MAGIC {
        return Err("the bytes are no LiquidLoad FMU state (magic TKSLLOAD missing)".into());
    }
    let word = |at: usize| u32::from_le_bytes(b[at..at + 4].try_into().expect("4 bytes"));
    if word(12) != LOAD_LEN as u32 {
        return Err(format!(
            "length = {} is invalid: must be {LOAD_LEN}",
            word(12)
        ));
    }
    if crc32(&b[..LOAD_LEN - 4]) != word(LOAD_LEN - 4) {
        return Err("the checksum does not match: the bytes are damaged".into());
    }
    if u128::from_le_bytes(b[16..32].try_into().expect("16 bytes")) != fingerprint {
        return Err("the state was made by another FMU (fingerprint differs)".into());
    }
    let state = S::from_bit(b[32]).ok_or_else(|| {
        format!(
            "FMI state byte {} is invalid: must be one of {}",
            b[32],
            S::BITS
        )
    })?;
    let flags = b[33];
    if flags & !(FLAG_TERMINATE | FLAG_ME_STATES | FLAG_LONGITUDINAL | FLAG_HELD_INVALID) != 0 {
        return Err(format!(
            "flags = {flags} is invalid: must use bits 1, 2, 4, 8 only"
        ));
    }
    let r: Vec<f64> = (0..N_REALS)
        .map(|i| {
            f64::from_bits(u64::from_le_bytes(
                b[REALS_AT + 8 * i..REALS_AT + 8 * i + 8]
                    .try_into()
                    .expect("8 bytes"),
            ))
        })
        .collect();
    let mut config = LoadFmuConfig::default();
    for (t, at) in [
        (EnumType::LoadMode, 34),
        (EnumType::PendulumSource, 35),
        (EnumType::Tank, 36),
        (EnumType::CompartmentFills, 37),
    ] {
        if !config.set_code(t, b[at] as i32) {
            return Err(format!("{} = {} is invalid", t.name(), b[at]));
        }
    }
    let c = &mut config.load;
    c.compartments = b[38] as usize;
    c.baffles_per_compartment = b[39] as usize;
    c.longitudinal_slosh = flags & FLAG_LONGITUDINAL != 0;
    c.origin = [r[0], r[1], r[2]];
    (c.tank.a, c.tank.b, c.tank_length, c.liquid_density) = (r[3], r[4], r[5], r[6]);
    (c.slosh_damping_ratio, c.solver.tolerance, c.solver.max_step) = (r[7], r[8], r[9]);
    c.longitudinal_damping_ratio = r[34];
    let inputs = super::LoadFmuInputs {
        kinematics: r[10..19].try_into().expect("9"),
        fill: r[19],
        fills: r[20..24].try_into().expect("4"),
    };
    let surge_at = 35;
    let modes_at = surge_at + SURGE_STATES;
    if let Some(i) = r[modes_at..].iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "{} = {} is invalid: must be finite",
            crate::liquid::SURGE_MODE_NAMES[i],
            r[modes_at + i]
        ));
    }
    let snapshot = LoadSnapshot {
        time: r[24],
        x: r[25..33].try_into().expect("8"),
        h_next: r[33],
        inputs: inputs.load_inputs(config.compartment_fills),
        surge: r[surge_at..modes_at].try_into().expect("the surge states"),
    };
    Ok(Saved {
        state,
        terminate_requested: flags & FLAG_TERMINATE != 0,
        held_valid: flags & FLAG_HELD_INVALID == 0,
        me_states: flags & FLAG_ME_STATES != 0,
        element: Some(ElementState {
            config,
            inputs,
            snapshot,
            me_surge: r[modes_at..].try_into().expect("the surge coordinates"),
        }),
        ..base
    })
}
