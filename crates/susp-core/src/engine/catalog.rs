//! What `susp list` shows (and Python's `susp.list()` returns): models, presets, controllers,
//! roads and metrics, with every key's unit, range, default and meaning.

use serde_json::{Value, json};

use crate::metrics::METRICS;
use crate::plant::params::PRESETS;
use crate::scenario::keys::{self, Default, Key, Kind};
use crate::scenario::multi_corner::BODY_PRESETS;
use crate::scenario::{MODELS, ROADS, registry};

fn key_json(k: &Key) -> Value {
    let (kind, range) = match k.kind {
        Kind::Real { min, max, min_open } => (
            "real",
            json!({"min": min, "max": max, "min_exclusive": min_open}),
        ),
        Kind::Int { min, max } => ("integer", json!({"min": min, "max": max})),
        Kind::Choice(opts) => ("choice", json!(opts)),
        Kind::Text => ("string", Value::Null),
        Kind::Pair => ("pair", Value::Null),
        // The length limit is in the key's error message; `allowed` holds ranges and choices.
        Kind::Increasing { .. } => ("strictly increasing list", Value::Null),
        Kind::Bool => ("bool", Value::Null),
        Kind::Matrix { .. } => ("matrix", Value::Null),
        // The options are those of the choice key the list is read for.
        Kind::Options { .. } => ("list of options", Value::Null),
    };
    let default = match k.default {
        Default::Required => json!("required"),
        Default::Optional => Value::Null,
        Default::Real(v) => json!(v),
        Default::Int(v) => json!(v),
        Default::Str(s) => json!(s),
        Default::Bool(b) => json!(b),
        Default::Preset => json!("preset"),
    };
    json!({"name": k.name, "unit": k.unit, "type": kind, "allowed": range, "default": default, "doc": k.doc})
}

fn signals_json(signals: &[crate::signal::SignalInfo]) -> Value {
    Value::Array(
        signals
            .iter()
            .map(|s| json!({"name": s.name, "unit": s.unit, "doc": s.doc}))
            .collect(),
    )
}

fn keys_json(groups: &[&[Key]]) -> Value {
    Value::Array(groups.iter().flat_map(|g| g.iter().map(key_json)).collect())
}

/// The catalogue as JSON data.
pub fn catalog() -> Value {
    let models: Vec<Value> = MODELS
        .iter()
        .map(|m| {
            json!({
                "name": m.name,
                "doc": m.doc,
                "keys": keys_json(m.params),
                "states": signals_json(m.states),
                "lag_states": signals_json(m.lag_states),
                "inputs": signals_json(m.inputs),
            })
        })
        .collect();
    let presets: Vec<Value> = PRESETS
        .iter()
        .map(|p| {
            let c = p.car;
            let h = p.hydraulic;
            let values = [
                c.ms, c.mu, c.ks, c.bs, c.kt, c.bt, h.area, h.ps, h.alpha, h.beta, h.gamma, h.tau,
            ];
            let params: Vec<Value> = keys::CAR_PARAMS
                .iter()
                .chain(keys::HYD_PARAMS)
                .zip(values)
                .map(|(k, v)| json!({"name": k.name, "value": v, "unit": k.unit, "doc": k.doc}))
                .collect();
            json!({"name": p.name, "source": p.source, "parameters": params})
        })
        .chain(BODY_PRESETS.iter().map(|p| {
            let params: Vec<Value> = p
                .params
                .keys()
                .iter()
                .zip(p.params.values())
                .map(|(k, v)| json!({"name": k.name, "value": v, "unit": k.unit, "doc": k.doc}))
                .collect();
            json!({"name": p.name, "source": p.source, "parameters": params})
        }))
        .collect();
    let controllers: Vec<Value> = registry::CONTROLLERS
        .iter()
        .map(|c| {
            let mut ks: Vec<&Key> = c.keys.iter().collect();
            if c.nominal {
                // The nominal model's parameters: those of every model the law drives, once.
                let groups = c.models.iter().flat_map(|m| crate::scenario::model_params(m).iter());
                for k in core::iter::once(&crate::scenario::NOMINAL)
                    .chain(groups.filter(|g| !keys::PLANT_ONLY.contains(g)))
                    .flat_map(|g| g.iter())
                {
                    if !ks.iter().any(|seen| seen.name == k.name) {
                        ks.push(k);
                    }
                }
            }
            let ks = Value::Array(ks.into_iter().map(key_json).collect());
            json!({"name": c.name, "doc": c.doc, "models": c.models, "nominal_model": c.nominal, "keys": ks})
        })
        .collect();
    let roads: Vec<Value> = ROADS
        .iter()
        .map(|r| json!({"name": r.name, "doc": r.doc, "keys": keys_json(&[r.keys])}))
        .collect();
    let metrics: Vec<Value> = METRICS
        .iter()
        .map(|m| json!({"name": m.name, "unit": m.unit, "doc": m.doc}))
        .collect();
    json!({
        "sim": keys_json(&[keys::SIM]),
        "vehicle": keys_json(&[crate::scenario::VEHICLE]),
        "controller": keys_json(&[registry::CONTROLLER]),
        "limits": keys_json(&[keys::LIMITS]),
        "metrics_table": keys_json(&[keys::METRICS]),
        "perturbation": keys_json(&[keys::PERTURBATION]),
        "perturbation_range": keys_json(&[keys::PERTURBATION_RANGE]),
        "composition": keys_json(&[keys::COMPOSE]),
        "variant": keys_json(&[keys::VARIANT]),
        "models": models,
        "presets": presets,
        "controllers": controllers,
        "roads": roads,
        "metrics": metrics,
    })
}
