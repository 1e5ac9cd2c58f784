//! `tanker threshold` (placeholder until the quasi-static module lands).

#[derive(clap::Args)]
pub struct ThresholdArgs {}

pub fn run(_: &ThresholdArgs) -> Result<(), String> {
    Err("threshold is not available yet".to_string())
}
