//! Work shared among threads without changing its result: item `k` goes to thread
//! `k % threads`, each item is computed on its own, and the results come back in the
//! items' order, so that a table is the same on any thread count.

/// `f(k, &items[k])` for every item, on `threads` scoped threads (1: on this one), in the
/// items' order.
pub fn round_robin<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(usize, &T) -> R + Sync,
) -> Vec<R> {
    let threads = threads.clamp(1, items.len().max(1));
    if threads == 1 {
        return items.iter().enumerate().map(|(k, x)| f(k, x)).collect();
    }
    let mut parts: Vec<Vec<R>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let f = &f;
                scope.spawn(move || {
                    items
                        .iter()
                        .enumerate()
                        .skip(t)
                        .step_by(threads)
                        .map(|(k, x)| f(k, x))
                        .collect::<Vec<R>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a worker thread panicked"))
            .collect()
    });
    // Thread t holds items t, t + threads, ...: interleave them back.
    let mut iters: Vec<_> = parts.iter_mut().map(|p| p.drain(..)).collect();
    (0..items.len())
        .map(|k| iters[k % threads].next().expect("one result per item"))
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_results_come_back_in_order_on_any_thread_count() {
        let items: Vec<u64> = (0..23).collect();
        let one = super::round_robin(&items, 1, |k, x| (k, x * x));
        for threads in [2, 3, 7, 64] {
            assert_eq!(super::round_robin(&items, threads, |k, x| (k, x * x)), one);
        }
        assert!(super::round_robin(&[] as &[u8], 4, |_, x| *x).is_empty());
    }
}
