//! First-order flux correction: what keeps second order admissible where
//! the MUSCL stage alone would not.
//!
//! A MUSCL stage (`kernels.rs`) reconstructs the primitive variables, so the
//! cell average is not a convex combination of its face values and a stage
//! can leave a cell with `rho <= 0` or `p <= 0` (near vacuum, strong
//! rarefactions) even though every face value is admissible. After such a
//! stage, the faces of each bad cell get the first-order flux of the same
//! method (both neighbours at zero slope, [`crate::scheme::FaceKernel::cell_first_order`]),
//! the cells next to them are recomputed, and this repeats until every cell
//! is admissible: the first-order flux correction of Lemaster & Stone
//! (ApJ 691, 2009, sec. 2; Athena++'s `fofc`), iterated to a fixed point
//! here because a neighbour with one corrected face can in turn go bad.
//!
//! Why it ends admissible: a cell whose faces are all corrected takes exactly
//! the first-order update `U_j - dt/dx (G(U_j, U_{j+1}) - G(U_{j-1}, U_j))` (in
//! 2D with both directions), which is admissible under the first-order
//! scheme's own CFL condition for a positivity-preserving first-order flux
//! (the kinetic splittings: Perthame, SIAM J. Numer. Anal. 29, 1992; the exact
//! Godunov flux: Einfeldt et al., J. Comput. Phys. 92, 1991; HLLC is proved
//! positive with Einfeldt's wave speeds, Batten et al., SIAM J. Sci. Comput.
//! 18, 1997, while ours takes Davis's, so for it this rests on the random
//! problems of `tests/robustness.rs` only). Every
//! pass corrects at least one more face or stops, so the loop ends; if a
//! cell with every face corrected is still bad, the first-order step itself
//! failed and the stage is reported non-physical as before. Limits: the
//! guarantee is that of the first-order scheme at the stage's time step
//! (the second SSP-RK2 stage uses the step chosen from `U^n`; the time loop
//! retakes a step whose second stage fails past `U1`'s one-cell limit); conservation
//! is kept because each face has one flux, periodic twins included (a face
//! and its periodic copy are corrected together).
//!
//! The round-off floor: on the random problems of `tests/robustness.rs`,
//! every cell that was still bad after taking the first-order update had an
//! internal energy `E - m^2/(2 rho)` below the round-off of its total energy
//! (cold gas at Mach numbers of 10^7 and more next to vacuum, `p / E` between
//! -4e-16 and 0). The floor takes exactly such cells: a computed
//! `E - m u / 2` in `[-16 eps E, 0]`, `eps` = [`f64::EPSILON`]. No
//! scheme in double precision resolves that internal energy; it is set to
//! `64 eps E` (energy added: at most `80 eps E` of that cell; counted in
//! [`Correction::floored_cells`]). Anything below `-16 eps E`, or a density
//! that is not positive, is a real failure and stops the run.
//!
//! Cost: nothing on a stage whose cells are all admissible (the stage
//! already measures them); otherwise the cells next to corrected faces are
//! recomputed one by one, single-threaded and in a fixed order, so the result
//! is bitwise the same for any thread count. A face flux that is not
//! corrected is recomputed with the same operations as the stage, so the
//! cells the correction does not touch keep their bits (tested).

/// A stage's new state seen by the correction: cells and faces by index,
/// and how to recompute a cell with some faces at first order.
pub trait CorrectableStage {
    fn cell_count(&self) -> usize;
    fn face_count(&self) -> usize;
    /// Whether the new state of `cell` is finite with `rho > 0` and `p > 0`.
    fn admissible(&self, cell: usize) -> bool;
    /// The faces of `cell` (each direction's two), with their periodic twins.
    fn faces(&self, cell: usize, out: &mut Vec<usize>);
    /// The interior cells on either side of `face`.
    fn cells(&self, face: usize, out: &mut Vec<usize>);
    /// Recompute the new state of `cell`, taking the first-order flux on
    /// the faces marked in `first_order`.
    fn recompute(&mut self, cell: usize, first_order: &[bool]);
    /// Give `cell` the round-off floor ([`round_off_floor`]); whether it is
    /// admissible then.
    fn floor(&mut self, cell: usize) -> bool;
}

/// What the correction did to a stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Correction {
    /// Faces given the first-order flux (a periodic pair counts twice).
    pub faces: u64,
    /// Cells given the round-off floor of internal energy.
    pub floored_cells: u64,
}

/// The total energy of a cell with density `rho`, kinetic energy `kinetic`
/// (`m u / 2`, computed as the stage computes it) and total energy `e_total`
/// whose internal energy is within round-off of zero: `64 eps E` of internal
/// energy (module doc); `None` if the cell is not such a case.
pub fn round_off_floor(rho: f64, kinetic: f64, e_total: f64) -> Option<f64> {
    let internal = e_total - kinetic;
    let eps = f64::EPSILON;
    let unresolved = internal >= -16.0 * eps * e_total && internal <= 0.0;
    let finite = rho.is_finite() && kinetic.is_finite() && e_total.is_finite();
    (finite && rho > 0.0 && e_total > 0.0 && unresolved).then_some(kinetic + 64.0 * eps * e_total)
}

/// Correct `stage` until every cell is admissible (module doc), or `None` if
/// a cell with all its faces corrected is still bad beyond round-off.
pub fn correct<S: CorrectableStage>(stage: &mut S) -> Option<Correction> {
    let mut first_order = vec![false; stage.face_count()];
    let mut corrected = 0u64;
    let mut bad: Vec<usize> = (0..stage.cell_count())
        .filter(|&c| !stage.admissible(c))
        .collect();
    let (mut faces, mut cells, mut touched) = (Vec::new(), Vec::new(), Vec::new());
    while !bad.is_empty() {
        touched.clear();
        for &cell in &bad {
            faces.clear();
            stage.faces(cell, &mut faces);
            for &face in &faces {
                if !first_order[face] {
                    first_order[face] = true;
                    corrected += 1;
                    cells.clear();
                    stage.cells(face, &mut cells);
                    touched.extend_from_slice(&cells);
                }
            }
        }
        if touched.is_empty() {
            break;
        }
        touched.sort_unstable();
        touched.dedup();
        for &cell in &touched {
            stage.recompute(cell, &first_order);
        }
        bad.extend_from_slice(&touched);
        bad.sort_unstable();
        bad.dedup();
        bad.retain(|&c| !stage.admissible(c));
    }
    for &cell in &bad {
        if !stage.floor(cell) {
            return None;
        }
    }
    Some(Correction {
        faces: corrected,
        floored_cells: bad.len() as u64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A toy stage on a ring of cells: a cell is admissible once both its
    /// faces are corrected or once it was never bad; checks the fixed point,
    /// the periodic twin and the count.
    struct Ring {
        bad_until_corrected: Vec<bool>,
        corrected_faces_of: Vec<usize>,
        n: usize,
    }

    impl CorrectableStage for Ring {
        fn cell_count(&self) -> usize {
            self.n
        }
        fn face_count(&self) -> usize {
            self.n + 1
        }
        fn admissible(&self, cell: usize) -> bool {
            !self.bad_until_corrected[cell] || self.corrected_faces_of[cell] == 2
        }
        fn faces(&self, cell: usize, out: &mut Vec<usize>) {
            for f in [cell, cell + 1] {
                out.push(f);
                if f == 0 || f == self.n {
                    out.push(self.n - f);
                }
            }
        }
        fn cells(&self, face: usize, out: &mut Vec<usize>) {
            if face >= 1 {
                out.push(face - 1);
            }
            if face < self.n {
                out.push(face);
            }
        }
        fn recompute(&mut self, cell: usize, first_order: &[bool]) {
            self.corrected_faces_of[cell] =
                first_order[cell] as usize + first_order[cell + 1] as usize;
        }
        fn floor(&mut self, _cell: usize) -> bool {
            false
        }
    }

    #[test]
    fn correction_reaches_a_fixed_point_with_periodic_twins() {
        let mut ring = Ring {
            bad_until_corrected: vec![true, false, false, false, false, false],
            corrected_faces_of: vec![0; 6],
            n: 6,
        };
        // Faces 0 and 1 of cell 0, and face 6, the periodic twin of face 0.
        let three = Correction {
            faces: 3,
            floored_cells: 0,
        };
        assert_eq!(correct(&mut ring), Some(three));
        assert_eq!(ring.corrected_faces_of, vec![2, 1, 0, 0, 0, 1]);
        let mut clean = Ring {
            bad_until_corrected: vec![false; 4],
            corrected_faces_of: vec![0; 4],
            n: 4,
        };
        let none = Correction {
            faces: 0,
            floored_cells: 0,
        };
        assert_eq!(correct(&mut clean), Some(none));
    }

    /// A cell that stays bad with every face corrected is a failure.
    #[test]
    fn correction_reports_a_first_order_failure() {
        struct Hopeless;
        impl CorrectableStage for Hopeless {
            fn cell_count(&self) -> usize {
                3
            }
            fn face_count(&self) -> usize {
                4
            }
            fn admissible(&self, cell: usize) -> bool {
                cell != 1
            }
            fn faces(&self, cell: usize, out: &mut Vec<usize>) {
                out.extend([cell, cell + 1]);
            }
            fn cells(&self, face: usize, out: &mut Vec<usize>) {
                if face >= 1 {
                    out.push(face - 1);
                }
                if face < 3 {
                    out.push(face);
                }
            }
            fn recompute(&mut self, _cell: usize, _first_order: &[bool]) {}
            fn floor(&mut self, _cell: usize) -> bool {
                false
            }
        }
        assert_eq!(correct(&mut Hopeless), None);
    }

    /// The floor takes only internal energies within round-off of zero, and
    /// leaves a positive one at the floor.
    #[test]
    fn round_off_floor_takes_only_round_off() {
        let e = 3.0e-8;
        let eps = f64::EPSILON;
        for internal in [0.0, -eps * e, -16.0 * eps * e] {
            let floored = round_off_floor(1e-9, e - internal, e).unwrap();
            assert!(floored - (e - internal) > 0.0);
            assert!(floored - e <= 80.0 * eps * e);
        }
        assert_eq!(round_off_floor(1e-9, e * (1.0 + 17.0 * eps), e), None);
        assert_eq!(
            round_off_floor(1e-9, 0.5 * e, e),
            None,
            "positive: not a case"
        );
        assert_eq!(round_off_floor(0.0, e, e), None);
        assert_eq!(round_off_floor(1e-9, f64::NAN, e), None);
    }
}
