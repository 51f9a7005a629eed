//! Times the stages of rendering one frame: `cargo run --release -p regolith-viz --example
//! frame_timing -- RUN_DIR/frames/000010.vtp`.

use regolith_viz::pictures::{self, ForceKind, Maxima, Norm, Scale};
use regolith_viz::{frame::read_frame, frame_chains};
use std::time::Instant;

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: frame_timing FRAME.vtp");
        std::process::exit(2);
    };
    let t = Instant::now();
    let f = match read_frame(std::path::Path::new(&path)) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let lap = |what: &str, t: &mut Instant| {
        println!("{what:<28} {:>8.1} ms", t.elapsed().as_secs_f64() * 1e3);
        *t = Instant::now();
    };
    let mut t = t;
    println!("{} grains, {} contacts", f.grain_count(), f.lines.len());
    lap("read .vtp", &mut t);
    let chains = frame_chains(&f);
    lap("force chains", &mut t);
    let bed = pictures::bed_bounds(&f);
    let norm = Norm::of(Scale::Frame, &f, Maxima::default());
    let c = pictures::force_distribution(&f, bed, 1800, "Bed", &norm);
    lap("bed force picture (draw)", &mut t);
    let png = c.png().unwrap_or_default();
    lap("bed force picture (PNG)", &mut t);
    println!(
        "  {} x {} px, {} kB",
        c.width(),
        c.height(),
        png.len() / 1000
    );
    let near = pictures::zoom_bounds(&f).unwrap_or(bed);
    let c = pictures::force_distribution(&f, near, 1200, "Appendage", &norm);
    let _ = c.png();
    lap("zoom force picture", &mut t);
    for kind in [ForceKind::Total, ForceKind::Contact] {
        let c = pictures::force_directions(&f, near, 1200, kind, 3e-4, &norm);
        let _ = c.png();
        lap(&format!("{kind:?} directions"), &mut t);
    }
    let c = pictures::contact_network(&f, near, 1200, &norm);
    let _ = c.png();
    lap("contact network", &mut t);
    let c = pictures::force_chains(&f, &chains, bed, 1800);
    let _ = c.png();
    lap("force chains picture", &mut t);
}
