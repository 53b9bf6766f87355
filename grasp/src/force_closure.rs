//! Force closure against gravity: the smallest finger normal force that holds an object's
//! weight under Coulomb friction with soft-finger torsion, as a second-order cone program.
//!
//! Variables per contact i: normal force λᵢ, tangential forces (tᵢₐ, tᵢᵦ), twisting moment
//! τᵢ about the normal; plus the bound s on every λᵢ. Minimise s subject to
//! Σ fᵢ = −m·g, Σ (rᵢ × fᵢ + τᵢ nᵢ) = 0 (moments about the centre of mass),
//! ‖(tᵢₐ, tᵢᵦ)‖ ≤ μ λᵢ, |τᵢ| ≤ γ λᵢ, 0 ≤ λᵢ ≤ s.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};
use nalgebra::{Point3, Unit, Vector3};

/// A finger contact: where it touches and the direction it pushes into the object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Where the pad touches the surface, metres, in the frame of the centre of mass and
    /// loads it is solved with (the world frame in the planner).
    pub point: Point3<f64>,
    /// Unit surface normal pointing into the object (the direction the finger pushes), same
    /// frame as `point`.
    pub normal: Unit<Vector3<f64>>,
}

/// Friction model of the finger pads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// Coulomb coefficient.
    pub mu: f64,
    /// Largest twisting moment per newton of normal force, metres.
    pub torsional: f64,
}

/// The cheapest way the contacts hold the load.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosureForces {
    /// The largest normal force any finger needs, newtons.
    pub max_normal_force: f64,
    /// Each contact's force (normal plus tangential), newtons, world frame.
    pub forces: Vec<Vector3<f64>>,
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ClosureFailure {
    #[error("no contact forces within the friction cones hold the load")]
    Infeasible,
    #[error("the cone solver stopped with status {0}")]
    Solver(SolverFailure),
}

/// Why the cone solver gave no answer; displayed as the solver's own words.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolverFailure {
    /// The solver refused the problem's data or settings (its message: clarabel's error
    /// holds an `io::Error`, so it is neither `Clone` nor `PartialEq`).
    #[error("{0}")]
    Setup(String),
    /// The solver stopped with neither an optimum nor proof of infeasibility.
    #[error("{0:?}")]
    Stopped(SolverStatus),
}

const VARS_PER_CONTACT: usize = 4;

/// The minimal finger force holding a load (a force, e.g. m·g, applied at `centre_of_mass`)
/// and a load moment about the centre of mass (e.g. the inertial −I·α of a shake): the
/// contacts must supply −`load` and −`moment`.
pub fn min_grip_wrench(
    contacts: &[Contact],
    centre_of_mass: &Point3<f64>,
    load: &Vector3<f64>,
    moment: &Vector3<f64>,
    friction: Friction,
) -> Result<ClosureForces, ClosureFailure> {
    let tangents: Vec<(Vector3<f64>, Vector3<f64>)> =
        contacts.iter().map(|c| tangent_basis(&c.normal)).collect();
    let mut program = ConeProgram::new(contacts.len());
    program.add_equilibrium(contacts, &tangents, centre_of_mass, load, moment);
    program.add_friction_cones(friction.mu);
    program.add_force_bounds(friction.torsional);
    let x = program.solve()?;
    Ok(read_forces(contacts, &tangents, &x))
}

/// The cone program under construction: constraint rows `A`, right-hand side `b` and the
/// cones the slacks `b − A·x` lie in, row blocks in the order of `cones`.
struct ConeProgram {
    n_contacts: usize,
    n_vars: usize,
    rows: Vec<Vec<f64>>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

impl ConeProgram {
    /// An empty program over `VARS_PER_CONTACT` variables per contact plus the bound s.
    fn new(n_contacts: usize) -> Self {
        Self {
            n_contacts,
            n_vars: VARS_PER_CONTACT * n_contacts + 1,
            rows: Vec::new(),
            b: Vec::new(),
            cones: Vec::new(),
        }
    }

    /// Index of the bound s on every normal force (the last variable).
    fn bound(&self) -> usize {
        self.n_vars - 1
    }

    /// Equilibrium: force rows then moment rows, A·x = −load / −moment (a zero cone of 6).
    fn add_equilibrium(
        &mut self,
        contacts: &[Contact],
        tangents: &[(Vector3<f64>, Vector3<f64>)],
        centre_of_mass: &Point3<f64>,
        load: &Vector3<f64>,
        moment: &Vector3<f64>,
    ) {
        for k in 0..6 {
            let mut row = vec![0.0; self.n_vars];
            for (i, c) in contacts.iter().enumerate() {
                let (ta, tb) = tangents[i];
                let r = c.point - centre_of_mass;
                let columns = [c.normal.into_inner(), ta, tb];
                for (j, dir) in columns.iter().enumerate() {
                    let value = if k < 3 { dir[k] } else { r.cross(dir)[k - 3] };
                    row[VARS_PER_CONTACT * i + j] = value;
                }
                if k >= 3 {
                    row[VARS_PER_CONTACT * i + 3] = c.normal[k - 3];
                }
            }
            self.rows.push(row);
            self.b.push(if k < 3 { -load[k] } else { -moment[k - 3] });
        }
        self.cones.push(ZeroConeT(6));
    }

    /// Friction cones: s = (μλ, tₐ, tᵦ) ∈ SOC, written as s = b − A·x with b = 0.
    fn add_friction_cones(&mut self, mu: f64) {
        for i in 0..self.n_contacts {
            let base = VARS_PER_CONTACT * i;
            for (j, scale) in [(0, mu), (1, 1.0), (2, 1.0)] {
                let mut row = vec![0.0; self.n_vars];
                row[base + j] = -scale;
                self.rows.push(row);
                self.b.push(0.0);
            }
            self.cones.push(SecondOrderConeT(3));
        }
    }

    /// Linear inequalities, s = −A·x ≥ 0: λ ≥ 0, s − λ ≥ 0, γλ ∓ τ ≥ 0 (γ = `torsional`).
    fn add_force_bounds(&mut self, torsional: f64) {
        let bound = self.bound();
        for i in 0..self.n_contacts {
            let base = VARS_PER_CONTACT * i;
            self.push_nonnegative(&[(base, 1.0)]);
            self.push_nonnegative(&[(bound, 1.0), (base, -1.0)]);
            self.push_nonnegative(&[(base, torsional), (base + 3, -1.0)]);
            self.push_nonnegative(&[(base, torsional), (base + 3, 1.0)]);
        }
        self.cones.push(NonnegativeConeT(4 * self.n_contacts));
    }

    /// One row −Σ vₖ·x_colₖ of a nonnegative cone (b = 0).
    fn push_nonnegative(&mut self, entries: &[(usize, f64)]) {
        let mut row = vec![0.0; self.n_vars];
        for &(col, v) in entries {
            row[col] = -v;
        }
        self.rows.push(row);
        self.b.push(0.0);
    }

    /// Minimises the bound s and returns the solution x, or why there is none.
    fn solve(&self) -> Result<Vec<f64>, ClosureFailure> {
        let a = CscMatrix::from(&self.rows);
        let p = CscMatrix::zeros((self.n_vars, self.n_vars));
        let mut q = vec![0.0; self.n_vars];
        q[self.bound()] = 1.0;
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &q, &a, &self.b, &self.cones, settings)
            .map_err(|e| ClosureFailure::Solver(SolverFailure::Setup(e.to_string())))?;
        solver.solve();
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(solver.solution.x),
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Err(ClosureFailure::Infeasible)
            }
            status => Err(ClosureFailure::Solver(SolverFailure::Stopped(status))),
        }
    }
}

/// The largest normal force (the bound s) and each contact's force, read off a solution.
fn read_forces(
    contacts: &[Contact],
    tangents: &[(Vector3<f64>, Vector3<f64>)],
    x: &[f64],
) -> ClosureForces {
    ClosureForces {
        max_normal_force: x[VARS_PER_CONTACT * contacts.len()],
        forces: (0..contacts.len())
            .map(|i| {
                let base = VARS_PER_CONTACT * i;
                let (ta, tb) = tangents[i];
                contacts[i].normal.into_inner() * x[base] + ta * x[base + 1] + tb * x[base + 2]
            })
            .collect(),
    }
}

/// Two unit vectors completing `n` to a right-handed orthonormal basis.
fn tangent_basis(n: &Unit<Vector3<f64>>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let a = n.cross(&helper).normalize();
    (a, n.cross(&a))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Minimal finger force holding `load` (a force, e.g. m·g, applied at `centre_of_mass`).
    pub fn min_grip_force(
        contacts: &[Contact],
        centre_of_mass: &Point3<f64>,
        load: &Vector3<f64>,
        friction: Friction,
    ) -> Result<ClosureForces, ClosureFailure> {
        min_grip_wrench(contacts, centre_of_mass, load, &Vector3::zeros(), friction)
    }

    const G: f64 = 9.81;

    fn contact(p: [f64; 3], n: [f64; 3]) -> Contact {
        Contact {
            point: Point3::from(p),
            normal: Unit::new_normalize(Vector3::from(n)),
        }
    }

    fn box_sides(half_width: f64) -> Vec<Contact> {
        vec![
            contact([-half_width, 0.0, 0.0], [1.0, 0.0, 0.0]),
            contact([half_width, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ]
    }

    #[test]
    fn solver_failures_read_as_the_solver_words() {
        // The text ends up in `RejectReason::ClosureSolver`, which reports print.
        let stopped = ClosureFailure::Solver(SolverFailure::Stopped(SolverStatus::MaxIterations));
        assert_eq!(
            stopped.to_string(),
            "the cone solver stopped with status MaxIterations"
        );
        let setup = SolverFailure::Setup("Bad input data: P not square".to_owned());
        assert_eq!(setup.to_string(), "Bad input data: P not square");
    }

    #[test]
    fn antipodal_box_needs_mg_over_two_mu() {
        for (mass, mu) in [(0.3, 0.5), (1.2, 0.8), (0.05, 0.2)] {
            let weight = Vector3::new(0.0, 0.0, -mass * G);
            let friction = Friction { mu, torsional: 0.0 };
            let forces =
                min_grip_force(&box_sides(0.03), &Point3::origin(), &weight, friction).unwrap();
            let expected = mass * G / (2.0 * mu);
            assert!(
                (forces.max_normal_force - expected).abs() < 1e-5 * expected.max(1.0),
                "mass {mass} μ {mu}: {} vs {expected}",
                forces.max_normal_force
            );
            let total: Vector3<f64> = forces.forces.iter().sum();
            assert!(
                (total + weight).norm() < 1e-6,
                "forces do not balance the weight"
            );
        }
    }

    #[test]
    fn frictionless_side_contacts_cannot_hold_weight() {
        let weight = Vector3::new(0.0, 0.0, -0.5 * G);
        let friction = Friction {
            mu: 0.0,
            torsional: 0.0,
        };
        let result = min_grip_force(&box_sides(0.03), &Point3::origin(), &weight, friction);
        assert_eq!(result, Err(ClosureFailure::Infeasible));
    }

    #[test]
    fn contacts_pushing_down_give_no_closure() {
        // Both fingers on the top face: every force in their cones points down, the load too.
        let contacts = vec![
            contact([-0.02, 0.0, 0.05], [0.0, 0.0, -1.0]),
            contact([0.02, 0.0, 0.05], [0.0, 0.0, -1.0]),
        ];
        let weight = Vector3::new(0.0, 0.0, -0.5 * G);
        let friction = Friction {
            mu: 0.5,
            torsional: 0.005,
        };
        let result = min_grip_force(&contacts, &Point3::origin(), &weight, friction);
        assert_eq!(result, Err(ClosureFailure::Infeasible));
    }

    #[test]
    fn offset_centre_of_mass_needs_torsion() {
        // Weight 5 cm off the contact line twists the object about that line: point contacts
        // cannot resist, soft fingers can with λ ≥ m·g·d / (2γ) per finger.
        let (mass, mu, gamma, d) = (0.4, 0.6, 0.005, 0.05);
        let weight = Vector3::new(0.0, 0.0, -mass * G);
        let com = Point3::new(0.0, d, 0.0);
        let point = Friction { mu, torsional: 0.0 };
        assert_eq!(
            min_grip_force(&box_sides(0.03), &com, &weight, point),
            Err(ClosureFailure::Infeasible)
        );
        let soft = Friction {
            mu,
            torsional: gamma,
        };
        let forces = min_grip_force(&box_sides(0.03), &com, &weight, soft).unwrap();
        let expected = (mass * G * d / (2.0 * gamma)).max(mass * G / (2.0 * mu));
        assert!(
            (forces.max_normal_force - expected).abs() < 1e-4 * expected,
            "{} vs {expected}",
            forces.max_normal_force
        );
    }
}
