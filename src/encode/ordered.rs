//! Produce in parallel, consume in order, with memory bounded by a reorder window: how
//! `render --video` encodes while it renders.

use std::collections::BTreeMap;
use std::sync::{Condvar, Mutex, PoisonError};

struct State<T, E> {
    /// The next item a worker takes.
    claim: usize,
    /// The next item the consumer takes.
    consume: usize,
    ready: BTreeMap<usize, T>,
    error: Option<E>,
    stop: bool,
}

/// Runs `produce(0..count)` on `threads` workers and `consume(j, item)` on the calling
/// thread for `j = 0, 1, …` in order. Workers take items in order and never run more than
/// `window` items ahead of the consumer, so at most `window` items are held at once. The
/// first error (of either side) stops the run and is returned.
pub fn run_in_order<T: Send, E: Send>(
    count: usize,
    threads: usize,
    window: usize,
    produce: &(dyn Fn(usize) -> Result<T, E> + Sync),
    consume: &mut dyn FnMut(usize, T) -> Result<(), E>,
) -> Result<(), E> {
    let window = window.max(1);
    let state = Mutex::new(State {
        claim: 0,
        consume: 0,
        ready: BTreeMap::new(),
        error: None,
        stop: false,
    });
    let cv = Condvar::new();
    let lock = || state.lock().unwrap_or_else(PoisonError::into_inner);
    let consumed = std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| loop {
                let j = {
                    let mut st = lock();
                    loop {
                        if st.stop || st.claim >= count {
                            return;
                        }
                        if st.claim < st.consume + window {
                            break;
                        }
                        st = cv.wait(st).unwrap_or_else(PoisonError::into_inner);
                    }
                    st.claim += 1;
                    st.claim - 1
                };
                let r = produce(j);
                let mut st = lock();
                match r {
                    Ok(v) => {
                        st.ready.insert(j, v);
                    }
                    Err(e) => {
                        st.error.get_or_insert(e);
                        st.stop = true;
                    }
                }
                cv.notify_all();
            });
        }
        loop {
            let (j, v) = {
                let mut st = lock();
                loop {
                    if st.stop || st.consume >= count {
                        return Ok(());
                    }
                    let j = st.consume;
                    if let Some(v) = st.ready.remove(&j) {
                        break (j, v);
                    }
                    st = cv.wait(st).unwrap_or_else(PoisonError::into_inner);
                }
            };
            let r = consume(j, v);
            let mut st = lock();
            if let Err(e) = r {
                st.stop = true;
                cv.notify_all();
                return Err(e);
            }
            st.consume += 1;
            cv.notify_all();
        }
    });
    consumed?;
    match state
        .into_inner()
        .unwrap_or_else(PoisonError::into_inner)
        .error
    {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn items_arrive_in_order_and_the_window_bounds_what_is_held() {
        let held = AtomicUsize::new(0);
        let most = AtomicUsize::new(0);
        let mut seen = Vec::new();
        let produce = |j: usize| -> Result<usize, ()> {
            let h = held.fetch_add(1, Ordering::SeqCst) + 1;
            most.fetch_max(h, Ordering::SeqCst);
            // Uneven work, so items finish out of order.
            std::thread::sleep(std::time::Duration::from_micros(
                ((j * 7919) % 5) as u64 * 200,
            ));
            Ok(j * j)
        };
        run_in_order(60, 4, 6, &produce, &mut |j, v| {
            held.fetch_sub(1, Ordering::SeqCst);
            seen.push((j, v));
            Ok(())
        })
        .unwrap();
        assert_eq!(seen, (0..60).map(|j| (j, j * j)).collect::<Vec<_>>());
        assert!(
            most.load(Ordering::SeqCst) <= 6,
            "{}",
            most.load(Ordering::SeqCst)
        );
    }

    #[test]
    fn the_first_error_stops_the_run() {
        let produced = AtomicUsize::new(0);
        let produce = |j: usize| {
            produced.fetch_add(1, Ordering::SeqCst);
            if j == 10 {
                Err("bad frame")
            } else {
                Ok(j)
            }
        };
        let mut got = Vec::new();
        let r = run_in_order(1000, 3, 4, &produce, &mut |j, _| {
            got.push(j);
            Ok(())
        });
        assert_eq!(r, Err("bad frame"));
        assert!(got.len() <= 10 && got.iter().enumerate().all(|(i, &j)| i == j));
        assert!(produced.load(Ordering::SeqCst) < 20);
        let r = run_in_order(100, 2, 4, &|j| Ok::<_, &str>(j), &mut |j, _| {
            if j == 5 {
                Err("full disk")
            } else {
                Ok(())
            }
        });
        assert_eq!(r, Err("full disk"));
    }
}
