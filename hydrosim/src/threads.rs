//! Work shared among threads without changing its result: each thread takes the next item
//! not yet taken (so a slow item does not hold up the others' share), each item is computed
//! on its own, and the results come back in the items' order, so that a table or a Monte
//! Carlo is the same on any thread count.

use std::sync::atomic::{AtomicUsize, Ordering};

/// `f(k, &items[k])` for every item, on `threads` scoped threads (1: on this one), in the
/// items' order.
pub fn map<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(usize, &T) -> R + Sync,
) -> Vec<R> {
    let threads = threads.clamp(1, items.len().max(1));
    if threads == 1 {
        return items.iter().enumerate().map(|(k, x)| f(k, x)).collect();
    }
    let next = AtomicUsize::new(0);
    let parts: Vec<Vec<(usize, R)>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                let (f, next) = (&f, &next);
                scope.spawn(move || {
                    let mut out = Vec::new();
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some(x) = items.get(k) else { break };
                        out.push((k, f(k, x)));
                    }
                    out
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a worker thread panicked"))
            .collect()
    });
    let mut slots: Vec<Option<R>> = std::iter::repeat_with(|| None).take(items.len()).collect();
    for (k, r) in parts.into_iter().flatten() {
        slots[k] = Some(r);
    }
    slots
        .into_iter()
        .map(|r| r.expect("one result per item"))
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_results_come_back_in_order_on_any_thread_count() {
        let items: Vec<u64> = (0..23).collect();
        let one = super::map(&items, 1, |k, x| (k, x * x));
        for threads in [2, 3, 7, 64] {
            assert_eq!(super::map(&items, threads, |k, x| (k, x * x)), one);
        }
        assert!(super::map(&[] as &[u8], 4, |_, x| *x).is_empty());
    }
}
