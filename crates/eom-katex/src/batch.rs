//! Many formulas at once, for a page: [`render_all`].
//!
//! KaTeX runs interpreted (QuickJS, no JIT), and a typical display formula
//! of eom's costs it about 2 ms on a 2-core machine, most of it KaTeX's own
//! layout and markup (the engine is created once per thread, not per call:
//! what a call adds around KaTeX is about a tenth of a millisecond). What
//! is left to win is therefore outside KaTeX: each distinct formula is
//! rendered once, and the distinct formulas are shared between the calling
//! thread and helper threads, each with its own engine. The helpers live
//! as long as the process (a thread's KaTeX takes 20–40 ms to load, as much
//! as a dozen formulas), and [`warm_up`] starts them, so that they load
//! KaTeX while the caller derives and simulates.
//!
//! Work is handed out one formula at a time from a shared queue, longest
//! first, so that a thread still loading KaTeX simply takes fewer; once
//! the queue is empty the caller renders what the helpers still hold
//! instead of waiting for them, so a helper that is not getting the
//! processor never holds the page up. Threads only help when cores are
//! free: on this 2-core machine with both kept busy by other builds (load
//! 4.8), the heavy top's 69 formulas took 333 ms with `render_all` against
//! 244 ms one after another on one thread (eom-katex's bench).

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{self, Sender};
use std::sync::{Arc, Mutex, OnceLock};

use crate::{render, Layout, Markup, RenderError};

/// At most this many threads render, the caller included: more engines
/// cost more loading than a page of formulas wins back.
const MAX_THREADS: usize = 4;

/// The formulas of `formulas`, each rendered with `markup` and `macros` as
/// [`render`] renders it, in the same order.
pub fn render_all(
    formulas: &[(&str, Layout)],
    markup: Markup,
    macros: &[(&str, &str)],
) -> Vec<Result<String, RenderError>> {
    // Distinct formulas, longest first (a formula's cost grows with its
    // length): the last ones handed out are then the short ones.
    let mut index: HashMap<(&str, Layout), usize> = HashMap::new();
    let mut distinct: Vec<(String, Layout)> = Vec::new();
    let slots: Vec<usize> = formulas
        .iter()
        .map(|&(f, layout)| {
            *index.entry((f, layout)).or_insert_with(|| {
                distinct.push((f.to_string(), layout));
                distinct.len() - 1
            })
        })
        .collect();
    let mut order: Vec<usize> = (0..distinct.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(distinct[i].0.len()));
    let job = Arc::new(Job {
        results: Mutex::new(vec![None; distinct.len()]),
        formulas: distinct,
        order,
        next: AtomicUsize::new(0),
        markup,
        macros: macros
            .iter()
            .map(|(n, e)| (n.to_string(), e.to_string()))
            .collect(),
    });
    // Only as many helpers as there are formulas beyond the caller's first.
    let wanted = job.formulas.len().saturating_sub(1);
    for h in helpers().iter().take(wanted) {
        if let Ok(h) = h.lock() {
            let _ = h.send(Task::Render(Arc::clone(&job)));
        }
    }
    job.work();
    // The queue is empty: what a helper still holds, the caller renders
    // too rather than wait for it. The last formulas handed out are the
    // shortest, so this costs little on an idle machine, and on a busy one
    // a helper that is not getting the processor (or has panicked) never
    // makes the page slower than the caller alone.
    job.work_left();
    let results = job.results.lock().unwrap_or_else(|e| e.into_inner());
    slots
        .into_iter()
        .map(|i| {
            results[i]
                .clone()
                .expect("every formula was rendered by a thread or by the caller")
        })
        .collect()
}

/// Starts the helper threads and has each load its KaTeX now, without
/// waiting for them: call it before other work to have the first
/// [`render_all`] find the engines loaded.
pub fn warm_up() {
    for h in helpers() {
        if let Ok(h) = h.lock() {
            let _ = h.send(Task::Load);
        }
    }
}

/// A page's formulas, shared by the threads rendering them.
struct Job {
    formulas: Vec<(String, Layout)>,
    /// Indices into `formulas`, in the order they are handed out.
    order: Vec<usize>,
    /// The next position in `order` to hand out.
    next: AtomicUsize,
    results: Mutex<Vec<Option<Result<String, RenderError>>>>,
    markup: Markup,
    macros: Vec<(String, String)>,
}

impl Job {
    /// Renders formulas from the queue until it is empty.
    fn work(&self) {
        let macros: Vec<(&str, &str)> = self
            .macros
            .iter()
            .map(|(n, e)| (n.as_str(), e.as_str()))
            .collect();
        loop {
            let position = self.next.fetch_add(1, Ordering::Relaxed);
            let Some(&i) = self.order.get(position) else {
                return;
            };
            self.render(i, &macros);
        }
    }

    /// Renders whatever has no result yet (a helper's, still in progress or
    /// lost).
    fn work_left(&self) {
        let missing: Vec<usize> = {
            let results = self.results.lock().unwrap_or_else(|e| e.into_inner());
            (0..results.len())
                .filter(|&i| results[i].is_none())
                .collect()
        };
        let macros: Vec<(&str, &str)> = self
            .macros
            .iter()
            .map(|(n, e)| (n.as_str(), e.as_str()))
            .collect();
        for i in missing {
            self.render(i, &macros);
        }
    }

    fn render(&self, i: usize, macros: &[(&str, &str)]) {
        let (formula, layout) = &self.formulas[i];
        let result = render(formula, *layout, self.markup, macros);
        // A formula rendered twice (by a helper and by the caller) renders
        // the same: the first result stays.
        let mut results = self.results.lock().unwrap_or_else(|e| e.into_inner());
        if results[i].is_none() {
            results[i] = Some(result);
        }
    }
}

enum Task {
    /// Load the thread's KaTeX.
    Load,
    /// Take formulas from the job.
    Render(Arc<Job>),
}

/// The helper threads, started on first use.
fn helpers() -> &'static [Mutex<Sender<Task>>] {
    static HELPERS: OnceLock<Vec<Mutex<Sender<Task>>>> = OnceLock::new();
    HELPERS.get_or_init(|| {
        let threads = std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .min(MAX_THREADS);
        (1..threads)
            .filter_map(|k| {
                let (tx, rx) = mpsc::channel::<Task>();
                std::thread::Builder::new()
                    .name(format!("katex-{k}"))
                    .spawn(move || {
                        for task in rx {
                            match task {
                                Task::Load => {
                                    let _ = render("x", Layout::Inline, Markup::Mathml, &[]);
                                }
                                Task::Render(job) => job.work(),
                            }
                        }
                    })
                    .ok()
                    .map(|_| Mutex::new(tx))
            })
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_in_the_order_asked_duplicates_included() {
        let formulas = [
            (r"\dot{\psi}", Layout::Inline),
            (r"x^2", Layout::Display),
            (r"\dot{\psi}", Layout::Inline),
            (r"\dot{\psi}", Layout::Display),
        ];
        let all = render_all(&formulas, Markup::default(), &[]);
        assert_eq!(all.len(), 4);
        for ((formula, layout), got) in formulas.iter().zip(&all) {
            let alone = render(formula, *layout, Markup::default(), &[]);
            assert_eq!(got, &alone, "{formula}");
        }
        assert_ne!(all[0], all[3], "the layout is part of what is rendered");
    }

    #[test]
    fn an_error_stays_with_its_formula() {
        let formulas = [
            ("a", Layout::Inline),
            (r"\frac{1}{", Layout::Display),
            ("b", Layout::Inline),
        ];
        let all = render_all(&formulas, Markup::default(), &[("\\q", "q")]);
        assert!(all[0].is_ok() && all[2].is_ok());
        let error = all[1].as_ref().unwrap_err();
        assert_eq!(error.formula, r"\frac{1}{");
    }

    #[test]
    fn macros_reach_every_thread() {
        warm_up();
        let many: Vec<String> = (0..12).map(|k| format!(r"\triple{{{k}}}")).collect();
        let formulas: Vec<(&str, Layout)> =
            many.iter().map(|f| (f.as_str(), Layout::Inline)).collect();
        let all = render_all(&formulas, Markup::Mathml, &[("\\triple", "#1#1#1")]);
        for (k, html) in all.iter().enumerate() {
            let html = html.as_ref().unwrap();
            // KaTeX sets the three copies as one number.
            assert!(html.contains(&format!("<mn>{k}{k}{k}</mn>")), "{html}");
        }
    }

    #[test]
    fn nothing_to_render_is_nothing() {
        assert!(render_all(&[], Markup::default(), &[]).is_empty());
    }
}
