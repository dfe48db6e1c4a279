//! Several runs at once: a work queue over `jobs` threads, used by `sph sweep` and the boom
//! study. Each item is handed out once, in order; results come back in item order whatever
//! the order they finish in. A panic in one item is caught and returned as its error, so it
//! stops nothing else.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The number of cores (1 where it cannot be told): the default thread budget of `sph run`,
/// `sph sweep` and `sph study`.
pub fn cores() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// Runs `work(k)` for every k in `0..n`, at most `jobs` at a time; `Err(message)` for an item
/// whose work panicked.
pub fn run_queue<R: Send>(
    n: usize,
    jobs: usize,
    work: &(dyn Fn(usize) -> R + Sync),
) -> Vec<Result<R, String>> {
    let results: Mutex<Vec<Option<Result<R, String>>>> = Mutex::new((0..n).map(|_| None).collect());
    let next = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..jobs.clamp(1, n.max(1)) {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= n {
                    break;
                }
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(k)))
                    .map_err(|p| format!("panicked: {}", panic_message(p.as_ref())));
                results.lock().unwrap_or_else(|e| e.into_inner())[k] = Some(r);
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err("the job did not report back".into())))
        .collect()
}

/// The message of a caught panic's payload.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_back_in_item_order_and_a_panic_stays_in_its_item() {
        let r = run_queue(7, 3, &|k| {
            if k == 4 {
                panic!("item four");
            }
            std::thread::sleep(std::time::Duration::from_millis((7 - k as u64) * 2));
            k * k
        });
        assert_eq!(r.len(), 7);
        for (k, v) in r.iter().enumerate() {
            if k == 4 {
                assert!(v.as_ref().unwrap_err().contains("item four"));
            } else {
                assert_eq!(*v.as_ref().unwrap(), k * k);
            }
        }
        assert!(run_queue(0, 2, &|k| k).is_empty());
    }
}
