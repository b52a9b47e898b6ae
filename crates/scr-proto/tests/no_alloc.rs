//! The hot paths do not touch the heap: parsing into a kept frame, the
//! server-side action parsers, and encoding into a reused buffer or a fixed
//! slice, on good and on bad input. Counted with a wrapping allocator.
// Implementing `GlobalAlloc` needs `unsafe`; it only forwards to `System`.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use scr_proto::{
    Action, Control, Identification, SensorFrame, ServerMessage, Strictness, parse_server_message,
};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

const CAPTURED: &[u8] = b"(angle -0.00285131)(curLapTime -0.982)(damage 0)(distFromStart 5355.5)(distRaced 0)(fuel 94)(gear 0)(lastLapTime 0)(opponents 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200)(racePos 1)(rpm 942.478)(speedX 0.000490489)(speedY 0.00175112)(speedZ -2.65566e-05)(track 4.00009 4.13803 4.61131 5.64089 7.96086 11.6046 15.2924 22.669 44.4473 200 94.8815 46.8272 31.2419 23.575 16.0793 11.346 9.25279 8.2885 7.99996)(trackPos 0.333322)(wheelSpinVel 0 0 0 0)(z 0.345261)(focus -1 -1 -1 -1 -1)\0";

#[test]
fn hot_paths_do_not_allocate() {
    let mut frame = SensorFrame::default();
    let mut out = Vec::with_capacity(4096);
    let mut fixed = [0u8; 2048];
    let ident = Identification::default();
    let bad: [&[u8]; 5] = [
        b"(track 1 2)",
        b"(angle x)",
        b"junk",
        b"(unknown 1)(gear 2",
        b"(speedX 1e400000)",
    ];
    let n = allocations(|| {
        for _ in 0..3 {
            frame.parse_into(CAPTURED, Strictness::Strict).unwrap();
            parse_server_message(CAPTURED, &mut frame, Strictness::Lenient).unwrap();
            parse_server_message(b"***restart***\0", &mut frame, Strictness::Strict).unwrap();
            for b in bad {
                let _ = frame.parse_into(b, Strictness::Lenient);
                let _ = Action::parse_strict(b);
            }
            let action = Action::parse(
                b"(accel 1)(brake 0)(gear 2)(steer 0.0172833)(clutch 0)(focus 0)(meta 0)",
            );
            Action::parse_strict(b"(accel 1)(gear 2)(steer -2.65566e-05)").unwrap();
            out.clear();
            frame.encode_into(&mut out);
            action.encode_into(&mut out);
            ident.encode_into(&mut out);
            ServerMessage::Restart.encode_into(&mut out);
            frame.encode_to_slice(&mut fixed).unwrap();
            action.encode_to_slice(&mut fixed[..10]).unwrap_err();
            assert_eq!(
                Control::classify(b"***shutdown***\0"),
                Some(Control::Shutdown)
            );
        }
    });
    assert_eq!(n, 0, "allocations on the hot path");
    // The counter works: building an owned message allocates.
    assert!(allocations(|| drop(std::hint::black_box(Identification::parse(b"SCR")))) > 0);
}
