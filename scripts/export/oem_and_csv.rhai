// Results out of relmo: the Burnett & Schaub Table 1 chief and deputy given a calendar epoch and
// written as CCSDS OEM (chief and deputy in EME2000, the relative motion in the chief's LVLH
// frame), CSV (header row of names with units, no comment lines) and JSON (with units, frame and
// epoch); then the 9:2 southern L2 NRHO of Earth-Moon, one period, likewise (its OEM is in km
// and km/s in the CR3BP rotating frame, stated in the file as not a CCSDS frame).
//
// The epoch is a UTC calendar date read by hifitime; times inside stay seconds from it.

let t0 = epoch("2027-03-01T12:00:00 UTC");
let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25.0), raan: 0.0, argp: deg(270.001), f: deg(90.0),
                      epoch: t0 });
let delta = #{ da: 0.0, de: 0.0002, di: deg(0.02), draan: 0.0, dargp: 0.0, df: deg(0.003) };
let x0 = chief.deputy(delta);
print(chief);
print(`deputy x0 = ${x0}`);

// The Table 1 constants, as in scripts/burnett_schaub/table1_constants.rhai.
let c = chief.modes("spherical").constants(x0);
check("Table 1 c3 [km]", c[2], 7.07, 0.005);     // Table 1, "Modal Constants": c = (., ., 7.07, ...)

// TDB runs ahead of UTC by the leap seconds (37 s since 2017), TT - TAI = 32.184 s and the
// periodic TDB - TT term (below 2 ms).
let tdb = t0.in_scale("TDB");
print(`epoch ${t0} = ${tdb}; TAI - UTC = ${t0.leap_seconds} s`);
// The same calendar reading in both scales: 37 + 32.184 s apart, within the 1.7 ms of TDB - TT.
invariant("12:00 UTC - 12:00 TDB on 2027-03-01 [s]", t0 - epoch("2027-03-01T12:00:00 TDB"), 37.0 + 32.184, 2e-3);
invariant("in_scale keeps the instant [s]", tdb - t0, 0.0, 1e-9);

// One orbit of chief and deputy, sampled every ~1/200 orbit.
let eph = chief.ephemerides(x0, #{ to: chief.period, points: 201 });
print(eph.chief);
print(eph.relative);
invariant("chief ephemeris at t = 0 is state0 [km]", (eph.chief.states[0] - chief.state0).norm(), 0.0, 1e-9);
invariant("relative ephemeris at t = 0 is x0 [km]", (eph.relative.states[0] - x0).norm(), 0.0, 1e-9);
// The LVLH rotation keeps lengths: the inertial range of the deputy is that of x0.
let d = eph.deputy.states[0] - eph.chief.states[0];
let range = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
invariant("inertial deputy range at t = 0 [km]", range, (x0[0] * x0[0] + x0[1] * x0[1] + x0[2] * x0[2]).sqrt(), 1e-9);

print("wrote " + write_oem(eph.chief, "table1_chief.oem", #{ object_name: "CHIEF", object_id: "2027-001A",
                                                            creation_date: t0 }));
print("wrote " + write_oem(eph.deputy, "table1_deputy.oem", #{ object_name: "DEPUTY", object_id: "2027-001B",
                                                              creation_date: t0 }));
print("wrote " + write_oem(eph.relative, "table1_relative.oem", #{ object_name: "DEPUTY", object_id: "2027-001B",
                                                                  center: "CHIEF", creation_date: t0 }));
print("wrote " + write_csv(eph.relative, "table1_relative.csv"));
print("wrote " + write_json(eph.relative, "table1_relative.json"));

// The 9:2 NRHO (scripts/families/nrho_9_2_modes.rhai): nine revolutions in two synodic months.
let em = cr3bp("earth-moon");
let nrho = em.halo(#{ l: 2, branch: "south", period: days(29.530589 / 4.5) });
print(nrho);
invariant("9:2 NRHO period: two synodic months / 4.5 [d]", nrho.period_days, 29.530589 / 4.5, 1e-6);
let ne = nrho.ephemeris(#{ points: 241, epoch: t0 });
print(ne);
invariant("NRHO ephemeris closes after one period [LU]", (ne.states[240] - ne.states[0]).norm(), 0.0, 1e-8);
print("wrote " + write_oem(ne, "nrho_9_2.oem", #{ object_name: "NRHO 9:2", object_id: "NRHO-9-2",
                                                 creation_date: t0 }));
print("wrote " + write_csv(ne, "nrho_9_2.csv"));
print("wrote " + write_json(ne, "nrho_9_2.json"));
