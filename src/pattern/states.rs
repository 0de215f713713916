//! Each render thread's evaluation states, one per modifier of the
//! pattern table in use (Radiance keeps one global evaluator; radfarm's
//! threads each keep their own, so evaluation shares nothing).
//!
//! A thread holds the states of one table at a time: a thread that
//! switches to another table (a test, a second renderer) starts afresh.

use crate::cal::{Compiled, State};
use std::cell::RefCell;

struct Table {
    id: u64,
    states: Vec<Option<State>>,
}

thread_local! {
    static STATES: RefCell<Table> = const { RefCell::new(Table { id: 0, states: Vec::new() }) };
}

/// Runs `f` on this thread's state for modifier slot `slot` of table
/// `table`, made for `code` on first use. Evaluations never nest, so the
/// state is borrowed only for the call.
#[inline]
pub fn with_state<R>(
    table: u64,
    slot: usize,
    code: &Compiled,
    f: impl FnOnce(&mut State) -> R,
) -> R {
    STATES.with(|cell| {
        let mut t = cell.borrow_mut();
        if t.id != table {
            t.id = table;
            t.states.clear();
        }
        if t.states.len() <= slot {
            t.states.resize_with(slot + 1, || None);
        }
        let st = t.states[slot].get_or_insert_with(|| State::new(code));
        f(st)
    })
}
