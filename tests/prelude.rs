//! The prelude is enough for the two kinds of chief: a Keplerian chief and the Floquet modes
//! of a CR3BP halo, each checked against an analytic identity.

use relmo::prelude::*;

#[test]
fn a_keplerian_chief_returns_to_its_state_after_one_period() {
    let el = crate::common::table1_chief();
    let chief = KeplerChief::of_body(&el, EARTH, false).unwrap();
    let (x0, x1) = (chief.state_at(0.0).unwrap(), chief.state_at(chief.period()).unwrap());
    assert!((x1 - x0).norm() < 1e-8 * x0.norm(), "{:e}", (x1 - x0).norm());
}

#[test]
fn floquet_modes_of_a_halo_reproduce_its_monodromy() {
    let em = Cr3bpModel::by_name("earth-moon").unwrap();
    let (x0, period) = crate::common::stable_l2_halo();
    let orbit = PeriodicOrbit::correct_guess(em, &x0, period, &Default::default()).unwrap();
    let modes = FloquetModes::new(&orbit, &FloquetOptions::default()).unwrap();
    let m = monodromy(&orbit, &IntegrationOptions::default()).unwrap();
    // B&S Eq. 2-5: M V = V exp(L T), i.e. eta(T) eta(0)^-1 is the monodromy of a fresh
    // propagation.
    let v_inverse = modes.eta(0.0).try_inverse().unwrap();
    let diff: Mat6 = modes.eta(orbit.period) * v_inverse - m.matrix;
    assert!(diff.norm() < 1e-8 * m.matrix.norm(), "{:e}", diff.norm());
}
