//! Two computations at once: the expansions' independent halves (the two modes of a torque
//! step, a step's two reductions, the body velocities, the two halves of a level of a large
//! sum) each take seconds at high orders, and the machines they run on have at least two cores.

/// (a(), b()), with b on a second thread; a panic in either is resumed here.
pub fn join<A, B: Send>(a: impl FnOnce() -> A, b: impl FnOnce() -> B + Send) -> (A, B) {
    std::thread::scope(|scope| {
        let handle = scope.spawn(b);
        let a = a();
        (a, handle.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)))
    })
}
