//! One sample of the paper's scene and its yardstick, as both sample benches run them:
//! the step (allocation, Eqs. (4)–(6), for three arms, then for each arm IK
//! (warm-started), q̇, q̈, RNEA, drive torques and Jᵀw) and the three arms' RNEA + frame
//! Jacobian at the same samples' q.

use coarm_carry::{Rig, Run};
use coarm_robot::Data;
use coarm_robot::nalgebra::{DVector, Matrix6xX, Vector3};
use coarm_scene::{ObjectState, Scene};
use std::path::Path;

/// The scene, its arms, its sample states and every sample's (q, q̇, q̈) per arm.
pub struct Paper {
    pub scene: Scene,
    pub rigs: Vec<Rig>,
    pub xi: Vec<f64>,
    pub states: Vec<ObjectState>,
    motions: Vec<Vec<[DVector<f64>; 3]>>,
}

impl Paper {
    pub fn load() -> Paper {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/wang1997_board.toml");
        let scene = Scene::load(&path).expect("the paper scene");
        let rigs = coarm_carry::rigs(&scene).expect("its robots");
        let xi = scene.fixed_xi().expect("fixed shares");
        let states: Vec<_> = scene.trajectory.states(scene.dt).collect();
        let mut paper = Paper {
            motions: vec![Vec::new(); rigs.len()],
            scene,
            rigs,
            xi,
            states,
        };
        let mut motions = std::mem::take(&mut paper.motions);
        let mut run = paper.run();
        for s in &paper.states {
            let sample = run.step(s).expect("feasible");
            for (m, a) in motions.iter_mut().zip(&sample.arms) {
                m.push([a.q.clone(), a.qd.clone(), a.qdd.clone()]);
            }
        }
        drop(run);
        paper.motions = motions;
        paper
    }

    /// A run to step through the states in order (IK warm-started as in a real run).
    pub fn run(&self) -> Run<'_> {
        Run::new(&self.scene, &self.rigs, &self.xi, self.scene.dt).expect("a run")
    }

    /// Sample `k` (modulo the trajectory) by the run; a torque, to keep it alive.
    pub fn step(&self, run: &mut Run, k: usize) -> f64 {
        let state = std::hint::black_box(&self.states[k % self.states.len()]);
        run.step(state).expect("feasible").arms[0].tau[0]
    }

    /// The yardstick's buffers: one `Data` and Jacobian per arm.
    pub fn yardstick_buffers(&self) -> (Vec<Data>, Vec<Matrix6xX<f64>>) {
        let data = self.rigs.iter().map(|r| r.model.new_data()).collect();
        let jac = self
            .rigs
            .iter()
            .map(|r| Matrix6xX::zeros(r.dof()))
            .collect();
        (data, jac)
    }

    /// The three arms' RNEA + frame Jacobian at sample `k`'s motion.
    pub fn yardstick(&self, (data, jac): &mut (Vec<Data>, Vec<Matrix6xX<f64>>), k: usize) -> f64 {
        let g = Vector3::new(0.0, 0.0, -9.8);
        let mut sum = 0.0;
        for (i, rig) in self.rigs.iter().enumerate() {
            let [q, qd, qdd] = &self.motions[i][k % self.states.len()];
            let (q, qd, qdd) = (q.as_slice(), qd.as_slice(), qdd.as_slice());
            rig.model
                .frame_jacobian(&mut data[i], q, rig.tool, &mut jac[i])
                .expect("jacobian");
            let tau = rig
                .model
                .rnea(&mut data[i], q, qd, qdd, &g, None)
                .expect("rnea");
            sum += tau[0] + jac[i][(0, 0)];
        }
        sum
    }
}
