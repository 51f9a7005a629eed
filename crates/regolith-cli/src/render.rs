//! `regolith render`: pictures and animations of a finished run (regolith-viz draws them),
//! also called at the end of `regolith run` when `output.render = true`.

use crate::CliError;
use std::path::{Path, PathBuf};

/// `regolith render` arguments.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// Run directory written by `regolith run` (with `.vtp` frames).
    pub run_dir: PathBuf,
    /// Draw every N-th frame (1: all).
    #[arg(long, default_value_t = 1)]
    pub stride: usize,
    /// Smallest force drawn in the direction pictures [N].
    #[arg(long, default_value_t = 3e-4)]
    pub threshold: f64,
    /// Colour scale of the force pictures: run (one maximum for the whole run, so frames and
    /// the animation compare), frame (each frame's own maximum) or a maximum force [N].
    #[arg(long, default_value = "run")]
    pub scale: String,
    /// Worker threads, 1 to 1024 (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No summary output.
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn cmd_render(args: &RenderArgs) -> Result<(), CliError> {
    if args.stride == 0 {
        return Err(CliError::Input("--stride = 0: must be >= 1".into()));
    }
    if !(args.threshold >= 0.0 && args.threshold.is_finite()) {
        return Err(CliError::Input(format!(
            "--threshold = {}: must be a force >= 0 [N]",
            args.threshold
        )));
    }
    let opts = regolith_viz::RenderOptions {
        stride: args.stride,
        direction_threshold: args.threshold,
        scale: regolith_viz::pictures::Scale::parse(&args.scale).map_err(CliError::Input)?,
        progress: (!args.quiet).then_some(render_progress as fn(usize, usize)),
        kind_of: regolith_io::scenario::kinds::run_kind,
        ..Default::default()
    };
    let pool = crate::pool(args.threads)?;
    pool.install(|| render_with(&args.run_dir, &opts, args.quiet))
}

/// A progress line of `regolith render` at every tenth of the frames.
fn render_progress(done: usize, total: usize) {
    let step = total.div_ceil(10).max(1);
    if done.is_multiple_of(step) || done == total {
        errln!("render: {done} of {total} frames drawn");
    }
}

/// Renders `dir` with `opts`, printing a one-line summary unless `quiet`.
fn render_with(
    dir: &Path,
    opts: &regolith_viz::RenderOptions,
    quiet: bool,
) -> Result<(), CliError> {
    // One render of a run directory at a time (their files would mix).
    let _lock = if dir.is_dir() {
        Some(crate::sweep::lock::SweepLock::take_single(
            dir,
            ".render.lock",
            "is rendering this run directory",
        )?)
    } else {
        None
    };
    let r = regolith_viz::render_run(dir, opts).map_err(|e| match e {
        regolith_viz::VizError::Input(m) => CliError::Input(m),
        regolith_viz::VizError::Runtime(m) => CliError::Runtime(m),
    })?;
    if !quiet {
        outln!(
            "rendered {} of {} frames ({} grains) into {}: {} files in {:.2} s \
             ({:.3} s per frame)",
            r.drawn,
            r.frames,
            r.grains,
            dir.display(),
            r.files.len(),
            r.seconds,
            r.seconds_per_frame
        );
    }
    Ok(())
}

/// `output.render = true` at the end of `regolith run`: plots always, frame pictures when
/// the run wrote `.vtp` frames.
pub fn cmd_render_dir(dir: &Path, quiet: bool) -> Result<(), CliError> {
    let opts = regolith_viz::RenderOptions {
        require_frames: false,
        progress: (!quiet).then_some(render_progress as fn(usize, usize)),
        kind_of: regolith_io::scenario::kinds::run_kind,
        ..Default::default()
    };
    render_with(dir, &opts, quiet)
}
