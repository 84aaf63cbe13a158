//! The particle-noise study (long: run on demand). Prints the tables recorded in
//! README.md, "Particle mode":
//! `cargo test --release --test particles_study -- --ignored --nocapture`.

use kfvs::flux::FluxName;
use kfvs::particles::study::{markdown, markdown_to_exact, noise_study};
use kfvs::particles::{Sampling, Shape};

#[test]
#[ignore]
fn particle_noise_table() {
    let ppcs = [10, 100, 1000, 10_000];
    let samplings = [Sampling::Random, Sampling::Halton, Sampling::Optimal];
    let runs = [
        (FluxName::Kaniel, Shape::Point),
        (FluxName::SandersPrendergast, Shape::Point),
        (FluxName::Maxwell, Shape::Point),
        (FluxName::Kaniel, Shape::Cell),
        (FluxName::Maxwell, Shape::Cell),
    ];
    for (flux, shape) in runs {
        let (reference, points) = noise_study(flux, 100, &ppcs, &samplings, shape, 3).unwrap();
        println!(
            "\n### {flux}, shape {shape}: L1(rho) between particle and finite-volume results, seed case, n = 100 (mean of 3 seeds)\n"
        );
        println!("{}", markdown(&reference, &points));
        println!("{}", markdown_to_exact(&points));
    }
}
