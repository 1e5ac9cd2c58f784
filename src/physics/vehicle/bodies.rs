//! What the single unit derives from its configuration and the fill (docs/model.md section 5,
//! "Bodies"): the pendulum of section 4 (from the tank geometry and eq (39), or from the modal
//! table) and the masses and geometry of the rolling bodies s, f and p, with the parameters'
//! products that each evaluation would otherwise compute again.

use std::sync::Arc;

use super::Model;
use crate::params::{LiquidModel, Mode, ModelConfig, ParamError, PendulumSource};
use crate::pendulum::{ModalTable, PendulumParams};

/// Mass and geometry data of the bodies at one fill (derived, never stored in a snapshot).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Bodies {
    pub(super) m_s: f64,
    pub(super) h_s: f64,
    pub(super) m_f: f64,
    pub(super) h1: f64,
    pub(super) m_p: f64,
    pub(super) a_p: f64,
    pub(super) b_p: f64,
    /// Tank centre above the roll axis B = h_s + b.
    pub(super) bc: f64,
    pub(super) m_total: f64,
    pub(super) iz: f64,
    pub(super) c_th: f64,
    /// Sums over the bodies that do not slosh (s and f): m_s + m_f, m_s h_s + m_f h1 and
    /// m_s h_s^2 + m_f h1^2 (the lean right-hand side needs only these).
    pub(super) m_sf: f64,
    pub(super) mh_sf: f64,
    pub(super) mh2_sf: f64,
    /// 2 / track width, the LTR's factor, and the fill's slosh frequency [Hz] (an output): both
    /// quotients of parameters, computed once per fill instead of once per step.
    pub(super) two_over_track: f64,
    pub(super) slosh_frequency_hz: f64,
    /// Parameters' products that each evaluation would otherwise compute again: m_total V and
    /// m_p V, with V the speed in vehicle mode and 0 otherwise.
    pub(super) m_total_v: f64,
    pub(super) m_p_v: f64,
    /// 1 / V in vehicle mode (0 otherwise: no tyre forces there).
    pub(super) inv_speed: f64,
}

impl Model {
    pub fn pendulum(&self) -> &PendulumParams {
        &self.eq.pendulum
    }
}

/// The modal table for `config` (None for the paper source); reuses `old` for the same tank section.
pub(super) fn modal_table_for(
    config: &ModelConfig,
    old: Option<&Arc<ModalTable>>,
) -> Option<Arc<ModalTable>> {
    if config.pendulum_source != PendulumSource::Modal || config.liquid == LiquidModel::Rigid {
        return None;
    }
    match old {
        Some(t) if t.section == config.section() => Some(t.clone()),
        _ => Some(Arc::new(ModalTable::new(config.section()))),
    }
}

pub(super) fn pendulum_for(
    config: &ModelConfig,
    modal: Option<&ModalTable>,
    fill: f64,
) -> Result<PendulumParams, ParamError> {
    if let Some(table) = modal {
        return PendulumParams::from_table(
            table,
            config.tank_length,
            config.liquid_density,
            fill,
            config.liquid,
        );
    }
    PendulumParams::new(
        config.section(),
        config.tank_length,
        config.liquid_density,
        fill,
        config.pendulum_source,
        config.liquid,
    )
}

impl Bodies {
    pub(super) fn new(config: &ModelConfig, p: &PendulumParams) -> Self {
        let tr = &config.truck;
        let h_s = tr.sprung_cg_height;
        let (m_p, a_p, b_p) = if config.liquid == LiquidModel::Rigid {
            (0.0, 0.0, 0.0)
        } else {
            (p.pendulum_mass, p.a_p, p.b_p)
        };
        let liquid = p.fixed_mass + m_p;
        let m_total = tr.sprung_mass + tr.unsprung_mass + liquid;
        let c_th = p.damping_coefficient(config.slosh_damping_ratio);
        let vehicle = config.mode == Mode::Vehicle;
        let v = if vehicle { config.speed } else { 0.0 };
        let two_over_track = 2.0 / tr.track_width;
        Self {
            m_s: tr.sprung_mass,
            h_s,
            m_f: p.fixed_mass,
            h1: h_s + p.h_f,
            m_p,
            a_p,
            b_p,
            bc: h_s + p.section.b,
            m_total,
            iz: tr.yaw_inertia + liquid * config.tank_length * config.tank_length / 12.0,
            c_th,
            m_sf: tr.sprung_mass + p.fixed_mass,
            mh_sf: tr.sprung_mass * h_s + p.fixed_mass * (h_s + p.h_f),
            mh2_sf: tr.sprung_mass * h_s * h_s + p.fixed_mass * (h_s + p.h_f) * (h_s + p.h_f),
            two_over_track,
            slosh_frequency_hz: p.frequency_hz(),
            m_total_v: m_total * v,
            m_p_v: m_p * v,
            inv_speed: if vehicle { 1.0 / config.speed } else { 0.0 },
        }
    }
}
