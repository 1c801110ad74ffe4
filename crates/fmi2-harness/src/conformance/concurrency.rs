//! Many instances of one FMU in one process.

use super::Subject;
use crate::OK;

/// Instances in one process stay independent, stepped interleaved or on parallel threads.
pub fn instances_are_independent(subject: &Subject<'_>) {
    let alone = {
        let i = subject.ready("alone");
        subject.run(&i, 0, 60)
    };
    // Interleaved with an instance driven by a different input.
    let a = subject.ready("a");
    let b = subject.ready("b");
    let mut rows = Vec::new();
    for n in 0..60 {
        let t = n as f64 * subject.step;
        assert_eq!(
            b.set_real(&[subject.input], &[-(subject.input_signal)(t) * 0.5]),
            OK
        );
        assert_eq!(b.do_step(t, subject.step), OK);
        rows.extend(subject.run(&a, n, n + 1));
    }
    assert_eq!(rows, alone, "interleaved with another instance");
    // On four threads at once.
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|k| {
                scope.spawn(move || {
                    let i = subject.ready(&format!("thread-{k}"));
                    subject.run(&i, 0, 60)
                })
            })
            .collect();
        for handle in handles {
            assert_eq!(
                handle.join().expect("thread"),
                alone,
                "stepped on its own thread"
            );
        }
    });
}

/// Many instances in one process, each stepped on a thread of its own at the same time and
/// driven by an input of its own, give bit for bit what each gives alone.
pub fn many_instances_on_many_threads(subject: &Subject<'_>, instances: usize) {
    let scaled = |k: usize, t: f64| (subject.input_signal)(t) * (1.0 - 0.05 * k as f64);
    let run = |k: usize| -> Vec<Vec<f64>> {
        let i = subject.ready(&format!("instance-{k}"));
        (0..120)
            .map(|n| {
                let t = n as f64 * subject.step;
                assert_eq!(i.set_real(&[subject.input], &[scaled(k, t)]), OK);
                assert_eq!(i.do_step(t, subject.step), OK, "{}", i.last_error());
                i.get_real(subject.outputs).expect("outputs")
            })
            .collect()
    };
    let alone: Vec<_> = (0..instances).map(run).collect();
    let barrier = std::sync::Barrier::new(instances);
    let together: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..instances)
            .map(|k| {
                let (run, barrier) = (&run, &barrier);
                scope.spawn(move || {
                    barrier.wait();
                    run(k)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread"))
            .collect()
    });
    for (k, (a, b)) in alone.iter().zip(&together).enumerate() {
        assert_eq!(a, b, "instance {k} on its own thread");
    }
    // The inputs differ, so the runs do (a test that cannot fail otherwise).
    assert_ne!(alone[0], alone[instances - 1]);
}
