use taylor_sph::boundary::{Boundary, History};
use taylor_sph::problems::smooth_pulse_bar;
use taylor_sph::{Scenario, Simulation, Snapshot};

fn run(scenario: &Scenario) -> Vec<Snapshot> {
    let mut sim = Simulation::new(scenario, false).expect("valid scenario");
    sim.run(|_, _| {}).expect("stable run").snapshots
}

#[test]
fn print_errors() {
    for d in [2.5e-3, 4e-3] {
        for (h, c) in [(1.0, 0.5)] {
            let mut all = vec![];
            for n in [51, 101, 201, 401, 801] {
                let mut s = smooth_pulse_bar(n, h, c);
                s.left = Boundary::Velocity {
                    history: History::SmoothPulse {
                        amplitude: 1.0,
                        duration: d,
                    },
                };
                s.output.snapshots = if d > 3e-3 {
                    vec![4.5e-3, 14.5e-3]
                } else {
                    vec![4e-3, 15e-3]
                };
                let e: Vec<_> = run(&s)
                    .iter()
                    .map(|s| s.errors.unwrap().l2_velocity.unwrap())
                    .collect();
                println!("d {d} h {h} C {c} N {n} {:?}", e);
                all.push(e);
            }
            for k in 0..2 {
                let xs: Vec<f64> = [50.0f64, 100., 200., 400., 800.]
                    .iter()
                    .map(|n| (1.0 / n).ln())
                    .collect();
                let ys: Vec<f64> = all.iter().map(|e| e[k].ln()).collect();
                let mx = xs.iter().sum::<f64>() / 5.0;
                let my = ys.iter().sum::<f64>() / 5.0;
                let slope = xs
                    .iter()
                    .zip(&ys)
                    .map(|(x, y)| (x - mx) * (y - my))
                    .sum::<f64>()
                    / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
                println!("fit order {slope}");
            }
        }
    }
}
