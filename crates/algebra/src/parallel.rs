//! Work on several cores: the expansions' independent halves (the two modes of a torque step, a
//! step's two reductions, the body velocities, the two halves of a level of a large sum) each
//! take seconds at high orders, and printing factors and formats many independent values; the
//! machines they run on have at least two cores.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// (a(), b()), with b on a second thread; a panic in either is resumed here.
pub fn join<A, B: Send>(a: impl FnOnce() -> A, b: impl FnOnce() -> B + Send) -> (A, B) {
    std::thread::scope(|scope| {
        let handle = scope.spawn(b);
        let a = a();
        (a, handle.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)))
    })
}

/// `items.iter().map(f)` on all cores, in `items`' order: each thread takes the next item
/// until none is left, so items of very different cost share the cores. A panic in `f` is
/// resumed here.
pub fn map_on_all_cores<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(items.len());
    if threads <= 1 {
        return items.iter().map(f).collect();
    }
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<R>>> = Mutex::new(items.iter().map(|_| None).collect());
    std::thread::scope(|scope| {
        let work = || {
            while let Some((i, item)) = next_item(&next, items) {
                let r = f(item);
                results.lock().unwrap_or_else(|poisoned| poisoned.into_inner())[i] = Some(r);
            }
        };
        let handles: Vec<_> = (1..threads).map(|_| scope.spawn(work)).collect();
        work();
        for h in handles {
            h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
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
    use super::map_on_all_cores;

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
