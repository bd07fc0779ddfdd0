//! `kind = "skyhook"`: the ideal sky-hook damper at every corner of every corner model (the
//! quarter car's one, the half and full car's each): one law, [`Skyhook`].

use super::{Law, ParseCx};
use crate::control::{Controller, Skyhook};
use crate::plant::CornerModel;
use crate::scenario::ScenarioError;
use crate::scenario::keys::{ControllerInfo, Default, Key, key, real};
use crate::scenario::reader::Table;

/// `kind = "skyhook"`.
pub const CTRL_SKYHOOK: &[Key] = &[real(
    "c_sky",
    "N s/m",
    0.0,
    1e7,
    Default::Real(3000.0),
    "sky-hook damping (F = −c_sky z_s')",
)];

/// `kind = "skyhook"`: F = −c_sky z_s'.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkyhookSpec {
    /// Sky-hook damping c_sky, N s/m.
    pub c_sky: f64,
}

impl Law for SkyhookSpec {
    const KINDS: &'static [ControllerInfo] = &[ControllerInfo {
        name: "skyhook",
        doc: "ideal sky-hook damper F = −c_sky z_s' (multi-corner models: f_i = −c_sky z_si' at every corner)",
        models: &["quarter-car", "full-car", "half-car"],
        keys: CTRL_SKYHOOK,
        nominal: false,
    }];

    fn parse(_: &str, t: &mut Table<'_, '_>, _: &ParseCx<'_>) -> Result<Self, ScenarioError> {
        Ok(Self {
            c_sky: t.real_req(key!(CTRL_SKYHOOK, "c_sky"))?,
        })
    }

    const LINEAR_CORNER_LAW: bool = true;

    fn corner_law<const N: usize, const C: usize, P: CornerModel<N, C>>(
        &self,
        nominal: P,
    ) -> Option<impl Controller<N, P> + Clone> {
        Some(Skyhook::new(self.c_sky, nominal))
    }
}
