//! wasm32 runtime for the `no_std` build: a small power-of-two size-class allocator over
//! `memory.grow`, and a panic handler that traps (panics are bugs; the exports validate inputs
//! so that none is reachable from JavaScript).

use core::alloc::{GlobalAlloc, Layout};
use core::arch::wasm32;
use core::cell::UnsafeCell;

const PAGE: usize = 65536;
const CLASSES: usize = 32;

struct State {
    free: [usize; CLASSES],
    bump: usize,
    end: usize,
}

struct SizeClassAlloc(UnsafeCell<State>);

// SAFETY: wasm32-unknown-unknown without atomics runs one thread.
unsafe impl Sync for SizeClassAlloc {}

#[global_allocator]
static ALLOC: SizeClassAlloc = SizeClassAlloc(UnsafeCell::new(State {
    free: [0; CLASSES],
    bump: 0,
    end: 0,
}));

fn class_of(layout: &Layout) -> Option<(usize, usize)> {
    let size = layout
        .size()
        .max(layout.align())
        .max(16)
        .checked_next_power_of_two()?;
    Some((size.trailing_zeros() as usize, size))
}

unsafe impl GlobalAlloc for SizeClassAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let st = &mut *self.0.get();
        let Some((c, size)) = class_of(&layout) else {
            return core::ptr::null_mut();
        };
        if c >= CLASSES {
            return core::ptr::null_mut();
        }
        if st.free[c] != 0 {
            let p = st.free[c];
            st.free[c] = *(p as *const usize);
            return p as *mut u8;
        }
        let align = layout.align().max(16);
        let mut start = (st.bump + align - 1) & !(align - 1);
        if start + size > st.end || st.end == 0 {
            let need = size + align;
            let pages = need.div_ceil(PAGE);
            let old = wasm32::memory_grow(0, pages);
            if old == usize::MAX {
                return core::ptr::null_mut();
            }
            let base = old * PAGE;
            if base != st.end {
                st.bump = base;
            }
            st.end = base + pages * PAGE;
            start = (st.bump + align - 1) & !(align - 1);
        }
        st.bump = start + size;
        start as *mut u8
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        let st = &mut *self.0.get();
        if let Some((c, _)) = class_of(&layout) {
            *(ptr as *mut usize) = st.free[c];
            st.free[c] = ptr as usize;
        }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let new_layout = Layout::from_size_align_unchecked(new_size, layout.align());
        if class_of(&layout).map(|c| c.0) == class_of(&new_layout).map(|c| c.0) {
            return ptr;
        }
        let p = self.alloc(new_layout);
        if !p.is_null() {
            core::ptr::copy_nonoverlapping(ptr, p, layout.size().min(new_size));
            self.dealloc(ptr, layout);
        }
        p
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    wasm32::unreachable()
}
