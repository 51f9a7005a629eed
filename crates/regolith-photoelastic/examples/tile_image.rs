//! A large test picture made on the fly: an image (PNG, JPEG or TIFF) repeated NX x NY times
//! into one PNG, for measuring what `photoelastic solve` takes on a 100-megapixel picture
//! (PEGS's 900 x 800 test image 11 x 13 times: 9900 x 10400 px, 103 MP). The disks of the
//! first tile keep their centres, so the image's centres file serves the big picture.
//!
//! `cargo run --profile ci -p regolith-photoelastic --example tile_image -- IMAGE NX NY OUT.png`
//! then `/usr/bin/time -v regolith photoelastic solve OUT.png --centers CENTRES --px-per-m
//! 8000 -q` (the "Maximum resident set size" line is the peak memory).

use regolith_photoelastic::images::{png_bytes, read_image};
use regolith_photoelastic::render::Picture;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let count = |s: &str| s.parse::<usize>().ok().filter(|n| (1..=64).contains(n));
    let (Some(nx), Some(ny)) = (
        args.get(2).and_then(|s| count(s)),
        args.get(3).and_then(|s| count(s)),
    ) else {
        eprintln!("usage: tile_image IMAGE NX NY OUT.png (NX, NY in 1..64)");
        std::process::exit(2);
    };
    let Some(out) = args.get(4) else {
        eprintln!("usage: tile_image IMAGE NX NY OUT.png");
        std::process::exit(2);
    };
    let tile = read_image(std::path::Path::new(&args[1])).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2);
    });
    let (w, h, ch) = (tile.width as usize, tile.height as usize, tile.channels);
    let (bw, bh) = (w * nx, h * ny);
    let mut data = vec![0.0f32; bw * bh * ch];
    for y in 0..bh {
        let src = &tile.data[(y % h) * w * ch..(y % h + 1) * w * ch];
        for tx in 0..nx {
            let at = (y * bw + tx * w) * ch;
            data[at..at + w * ch].copy_from_slice(src);
        }
    }
    let big = Picture {
        width: bw as u32,
        height: bh as u32,
        channels: ch,
        data,
    };
    let png = png_bytes(&big).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(1);
    });
    std::fs::write(out, png).unwrap_or_else(|e| {
        eprintln!("error: cannot write {out}: {e}");
        std::process::exit(1);
    });
    println!(
        "wrote {out}: {bw} x {bh} px ({:.1} MP)",
        (bw * bh) as f64 / 1e6
    );
}
