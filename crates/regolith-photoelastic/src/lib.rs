//! regolith-photoelastic: what the seed's camera would see (chapter 4: photoelastic disks
//! under a circular polariscope), and the G^2 force proxy of any photoelastic image.
//!
//! - [`stress`]: the Flamant field of a loaded disk and the polariscope's intensity;
//! - [`render`]: the camera (supersampling, blur, vignetting, noise, 8 bits);
//! - [`scene`]: the disks, walls and bodies of a run's frame, with the ground truth;
//! - [`gradient`]: G^2 per disk and per contact of an image;
//! - [`images`]: reading PNG, JPEG and TIFF, writing PNG and the animation;
//! - [`centres`]: disk centres from PEGS's text, our CSV or our JSON sidecars;
//! - [`detect`]: disks by the circular Hough transform;
//! - [`calibrate`]: the G^2 = a F + b line of diametric loads;
//! - [`solve`] and [`network`]: contact forces from the fringes, disk by disk and per image;
//! - [`sequence`]: a sequence of images solved frame by frame, disks tracked, its tables;
//! - [`noise`]: an image's camera noise, from its disks' pixels;
//! - [`compare`]: a disk's fit beside its pixels.
//!
//! # G^2 of a disk under a diametric load
//!
//! A 7 mm disk drawn 20 px in radius under growing diametric loads, seen in a dark-field
//! polariscope (fringe value 140 N/m per fringe): below a fringe its G^2 grows with the force,
//! what `regolith photoelastic calibrate` fits a line to.
//!
//! ```
//! use regolith_photoelastic::calibrate::diametric;
//! use regolith_photoelastic::render::{Camera, Colour, Optics};
//! use regolith_photoelastic::stress::Field;
//!
//! let optics = Optics { fsigma: [140.0; 3], field: Field::Dark, colour: Colour::Mono };
//! let points = diametric(0.007, 20.0, &optics, &Camera::default(), &[0.05, 0.1, 0.2]);
//! assert!(points.windows(2).all(|p| p[1].g2 > p[0].g2), "{points:?}");
//! assert!(points[0].g2 > 0.0);
//! ```
#![deny(missing_docs)]

pub mod calibrate;
pub mod centres;
pub mod compare;
pub mod detect;
pub mod gradient;
pub mod images;
pub mod network;
pub mod noise;
pub mod render;
pub mod run;
pub mod scene;
pub mod sequence;
pub mod solve;
pub mod stress;

/// Why a photoelastic command failed.
#[derive(Debug, Clone, PartialEq)]
pub enum PhotoError {
    /// The input is not usable (a file, a key or an option): exit 2.
    Input(String),
    /// Writing failed: exit 1.
    Runtime(String),
}

impl std::fmt::Display for PhotoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PhotoError::Input(m) | PhotoError::Runtime(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for PhotoError {}

#[cfg(test)]
mod tests {
    use crate::render::Colour;
    use crate::scene::ContactWidth;
    use crate::stress::Field;

    #[test]
    fn every_keyword_of_the_scenario_tables_is_known_here() {
        for n in Field::NAMES {
            assert_eq!(Field::from_name(n).map(Field::name), Some(n));
        }
        for n in Colour::NAMES {
            assert_eq!(Colour::from_name(n).map(Colour::name), Some(n));
        }
        for n in ContactWidth::NAMES {
            assert!(ContactWidth::from_name(n).is_some(), "{n}");
        }
    }
}
