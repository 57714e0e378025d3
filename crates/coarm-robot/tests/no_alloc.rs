//! Evaluations with a reused Data allocate nothing (counted by a global allocator).

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use coarm_robot::IkOptions;
use coarm_robot::nalgebra::{Matrix6xX, Vector3, Vector6};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let r = f();
    (r, ALLOCATIONS.load(Ordering::Relaxed) - before)
}

// One test function only: the counter is global and tests run on parallel threads.
#[test]
fn evaluations_do_not_allocate() {
    for case in common::cases() {
        let m = &case.model;
        let n = m.dof();
        let mut d = m.new_data();
        let mut j = Matrix6xX::zeros(n);
        let f = case.frames[0];
        let g = Vector3::new(0.0, 0.0, -9.81);
        let w = Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3);
        let mut rng = common::Rng(1);
        let q = rng.q_in_limits(m, 0.1);
        let q2 = rng.q_in_limits(m, 0.1);
        let qd = rng.vec(n, 1.0);
        let qdd = rng.vec(n, 1.0);
        let ((), allocs) = count(|| {
            for q in [&q, &q2] {
                m.forward_kinematics(&mut d, q).unwrap();
                d.frame_pose(f).unwrap();
                m.frame_jacobian(&mut d, q, f, &mut j).unwrap();
                m.frame_velocity(&mut d, q, &qd, f).unwrap();
                m.frame_bias_acceleration(&mut d, q, &qd, f).unwrap();
                m.rnea(&mut d, q, &qd, &qdd, &g, Some((f, &w))).unwrap();
                m.gravity_torques(&mut d, q, &g).unwrap();
                m.mass_matrix(&mut d, q).unwrap();
                m.kinetic_energy(&mut d, q, &qd).unwrap();
                m.center_of_mass(&mut d, q).unwrap();
            }
        });
        assert_eq!(allocs, 0, "{}", case.name);
        // IK: the search allocates nothing; the returned q is the one allocation.
        let target = common::pose(m, &mut d, &q, f);
        let start: Vec<f64> = q.iter().map(|x| x + 0.02).collect();
        let opt = if case.name == "scara" {
            IkOptions::position_and_yaw()
        } else {
            IkOptions::default()
        };
        let (sol, allocs) = count(|| m.inverse_kinematics(&mut d, f, &target, &start, &opt));
        assert!(sol.is_ok(), "{}", case.name);
        assert_eq!(allocs, 1, "{}", case.name);
        // The solver into a buffer: nothing at all where the start or the closed form solves.
        let solver = m.ik_solver(f, &opt).unwrap();
        let mut out = vec![0.0; n];
        for from in [&q, &start] {
            let (it, allocs) = count(|| solver.solve_into(m, &mut d, &target, from, &mut out));
            assert!(it.is_ok(), "{}", case.name);
            if case.name == "puma" || case.name == "scara" || from == &q {
                assert_eq!(allocs, 0, "{} from {from:?}", case.name);
            }
        }
    }
}
