//! A panic inside a library the grader drives (the front end's parsers on its own thread,
//! naga's shader writers while a program is built: they have reached `unreachable!` on
//! programs OpenGL accepts), caught and told as the grader's limitation on that program
//! instead of ending the run; the panic hook stays quiet for it, so that a student reads
//! the verdict, not a backtrace.

use std::cell::Cell;
use std::panic::{self, AssertUnwindSafe};
use std::sync::Once;

thread_local! {
    static CONTAINED: Cell<bool> = const { Cell::new(false) };
}

/// Runs `work`; a panic in it comes back as its message.
pub fn contained<T>(work: impl FnOnce() -> T) -> Result<T, String> {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if !CONTAINED.with(Cell::get) {
                previous(info);
            }
        }));
    });
    let was = CONTAINED.with(|c| c.replace(true));
    let result = panic::catch_unwind(AssertUnwindSafe(work));
    CONTAINED.with(|c| c.set(was));
    result.map_err(|payload| super::panic_message(payload.as_ref()))
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_panic_comes_back_as_its_message() {
        assert_eq!(super::contained(|| 7), Ok(7));
        let caught = super::contained(|| -> u32 { panic!("unreachable: Expression [86]") });
        assert_eq!(caught, Err("unreachable: Expression [86]".to_owned()));
    }
}
