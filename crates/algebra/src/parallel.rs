//! Work on several cores: the expansions' independent halves (the two modes of a torque step, a
//! step's two reductions, the body velocities, the two halves of a level of a large sum) each
//! take seconds at high orders, and printing factors and formats many independent values; the
//! machines they run on have at least two cores.
//!
//! Work nests (a sum's halves multiply large polynomials, whose slices share the cores too), so
//! threads are started only for idle cores: [`WORKING`] counts the threads at work, a thread
//! that waits for the ones it started gives its core back while it waits, and where no core is
//! idle the work runs on the calling thread. Two levels that each took both cores made the
//! sleigh's order 5 spend 5 % more CPU on the same work.
//!
//! A started thread joins the caller's base of denominator integers, where it has one
//! ([`crate::FactoredNumber`]): the numbers of an expansion at a point cross between them.

use crate::factored_number::SharedBase;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

/// Threads at work on this module's tasks, the first caller's included.
static WORKING: AtomicUsize = AtomicUsize::new(1);

fn cores() -> usize {
    static CORES: OnceLock<usize> = OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// How many cores are idle now (a hint: another thread may claim them first).
pub(crate) fn idle_cores() -> usize {
    cores().saturating_sub(WORKING.load(Ordering::Relaxed))
}

/// Up to `want` more threads, as many as there are idle cores, counted as working.
fn claim(want: usize) -> usize {
    let mut now = WORKING.load(Ordering::Relaxed);
    loop {
        let take = cores().saturating_sub(now).min(want);
        if take == 0 {
            return 0;
        }
        match WORKING.compare_exchange_weak(now, now + take, Ordering::AcqRel, Ordering::Relaxed) {
            Ok(_) => return take,
            Err(seen) => now = seen,
        }
    }
}

/// A started thread's claim, given back when its work ends (or panics).
struct Claimed;

impl Drop for Claimed {
    fn drop(&mut self) {
        WORKING.fetch_sub(1, Ordering::AcqRel);
    }
}

/// `wait()` with the calling thread's core given back meanwhile.
fn waiting<R>(wait: impl FnOnce() -> R) -> R {
    WORKING.fetch_sub(1, Ordering::AcqRel);
    let r = wait();
    WORKING.fetch_add(1, Ordering::AcqRel);
    r
}

/// (a(), b()), with b on a second thread where a core is idle; a panic in either is resumed here.
pub fn join<A, B: Send>(a: impl FnOnce() -> A, b: impl FnOnce() -> B + Send) -> (A, B) {
    if claim(1) == 0 {
        return (a(), b());
    }
    let base = SharedBase::of_this_thread();
    std::thread::scope(|scope| {
        let handle = scope.spawn(move || {
            let _claimed = Claimed;
            let _base = base.map(SharedBase::enter);
            b()
        });
        let a = a();
        let b = waiting(|| handle.join());
        (a, b.unwrap_or_else(|panic| std::panic::resume_unwind(panic)))
    })
}

/// `items.iter().map(f)` on the idle cores, in `items`' order: each thread takes the next item
/// until none is left, so items of very different cost share the cores. A panic in `f` is
/// resumed here.
pub fn map_on_all_cores<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let started = if items.len() < 2 { 0 } else { claim(cores().min(items.len()) - 1) };
    if started == 0 {
        return items.iter().map(f).collect();
    }
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<R>>> = Mutex::new(items.iter().map(|_| None).collect());
    let work = || {
        while let Some((i, item)) = next_item(&next, items) {
            let r = f(item);
            results.lock().unwrap_or_else(|poisoned| poisoned.into_inner())[i] = Some(r);
        }
    };
    let work = &work;
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..started)
            .map(|_| {
                let base = SharedBase::of_this_thread();
                scope.spawn(move || {
                    let _claimed = Claimed;
                    let _base = base.map(SharedBase::enter);
                    work()
                })
            })
            .collect();
        work();
        let joined: Vec<_> = waiting(|| handles.into_iter().map(|h| h.join()).collect());
        for j in joined {
            j.unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        }
    });
    // Every index was taken exactly once and filled, or a panic was resumed above.
    results.into_inner().unwrap_or_else(|poisoned| poisoned.into_inner()).into_iter().flatten().collect()
}

fn next_item<'a, T>(next: &AtomicUsize, items: &'a [T]) -> Option<(usize, &'a T)> {
    let i = next.fetch_add(1, Ordering::Relaxed);
    items.get(i).map(|item| (i, item))
}

#[cfg(test)]
mod tests {
    use super::{cores, join, map_on_all_cores};
    use std::sync::atomic::{AtomicUsize, Ordering::SeqCst};

    /// Maps within maps (and joins within them) start threads only for idle cores: never more
    /// closures at work at once than cores, and every result in its place.
    #[test]
    fn nested_work_never_takes_more_threads_than_cores() {
        let (now, most) = (AtomicUsize::new(0), AtomicUsize::new(0));
        let at_work = |value: u64| {
            most.fetch_max(now.fetch_add(1, SeqCst) + 1, SeqCst);
            std::thread::sleep(std::time::Duration::from_millis(2));
            now.fetch_sub(1, SeqCst);
            value
        };
        let items: Vec<u64> = (0..6).collect();
        let sums = map_on_all_cores(&items, |&i| {
            let inner = map_on_all_cores(&items, |&j| at_work(i * j)).iter().sum::<u64>();
            let (x, y) = join(|| at_work(i), || at_work(2 * i));
            inner + x + y
        });
        assert_eq!(sums, items.iter().map(|i| i * 15 + 3 * i).collect::<Vec<_>>());
        assert!(most.load(SeqCst) <= cores(), "{} at once on {} cores", most.load(SeqCst), cores());
    }

    #[test]
    fn the_map_keeps_the_items_order() {
        let items: Vec<u64> = (0..200).collect();
        // Uneven costs, so the threads finish out of order.
        let squares = map_on_all_cores(&items, |&k| {
            if k % 40 == 0 {
                std::thread::sleep(std::time::Duration::from_millis(3));
            }
            k * k
        });
        assert_eq!(squares, items.iter().map(|k| k * k).collect::<Vec<_>>());
        assert!(map_on_all_cores(&[] as &[u64], |k| *k).is_empty());
    }
}
