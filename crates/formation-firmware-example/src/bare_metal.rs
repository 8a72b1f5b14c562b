//! Startup, vector table, fault handlers, the USART and the frame loop of the image.

use core::sync::atomic::{AtomicU32, Ordering};

use formation_firmware_example::ticks::{self, MEASURED, Probe};
use formation_wire::{Deframer, Kind, MAX_FRAME, Server};

mod uart;

// Reset: enable the FPU (CPACR: full access to CP10 and CP11) and the MemManage, BusFault
// and UsageFault handlers (SHCSR), before any code that may use a floating-point
// register; then the Rust entry. In assembly so that no FP instruction precedes it.
core::arch::global_asm!(
    ".section .text.reset,\"ax\",%progbits",
    ".global reset",
    ".type reset,%function",
    ".thumb_func",
    "reset:",
    "ldr r0, =0xE000ED88",
    "ldr r1, [r0]",
    "orr r1, r1, #(0xF << 20)",
    "str r1, [r0]",
    "ldr r0, =0xE000ED24",
    "ldr r1, [r0]",
    "orr r1, r1, #(0x7 << 16)",
    "str r1, [r0]",
    "dsb",
    "isb",
    "bl firmware_main",
    "b .",
    ".ltorg",
);

unsafe extern "C" {
    static _stack_top: u32;
    fn reset();
}

/// Configurable Fault Status Register.
const CFSR: usize = 0xE000_ED28;
/// HardFault Status Register.
const HFSR: usize = 0xE000_ED2C;

/// The Cortex-M vector table: initial stack pointer, reset, then the 14 system exceptions
/// (NMI, HardFault, MemManage, BusFault, UsageFault, 4 reserved, SVCall, DebugMonitor,
/// reserved, PendSV, SysTick); no peripheral interrupt is enabled.
#[repr(C)]
pub struct Vectors {
    stack_top: *const u32,
    handlers: [Option<unsafe extern "C" fn()>; 15],
}

// SAFETY: read only by the hardware at reset and on exceptions
unsafe impl Sync for Vectors {}

/// An exception that does not belong to the image: report it and stop.
const FAULT: Option<unsafe extern "C" fn()> = Some(on_fault);

#[unsafe(link_section = ".vector_table")]
#[unsafe(no_mangle)]
/// The vector table the core boots from.
pub static VECTORS: Vectors = Vectors {
    stack_top: &raw const _stack_top,
    handlers: [
        Some(reset),
        FAULT,
        FAULT,
        FAULT,
        FAULT,
        FAULT,
        None,
        None,
        None,
        None,
        FAULT,
        FAULT,
        None,
        FAULT,
        FAULT,
    ],
};

/// Reports the exception over the USART as a `Fault` frame, then waits for ever.
unsafe extern "C" fn on_fault() {
    let exception: u32;
    // SAFETY: reads the IPSR, no side effect
    unsafe { core::arch::asm!("mrs {}, ipsr", out(reg) exception) };
    // SAFETY: architectural System Control Block registers, always readable
    let (cfsr, hfsr) =
        unsafe { (core::ptr::read_volatile(CFSR as *const u32), core::ptr::read_volatile(HFSR as *const u32)) };
    let mut payload = [0u8; 12];
    for (dst, v) in payload.chunks_exact_mut(4).zip([exception & 0x1FF, cfsr, hfsr]) {
        dst.copy_from_slice(&v.to_le_bytes());
    }
    send(Kind::Fault, &payload);
    loop {
        core::hint::spin_loop();
    }
}

/// One frame of `kind` out of the USART.
fn send(kind: Kind, payload: &[u8]) {
    let mut out = [0u8; 32];
    if let Some(n) = formation_wire::encode_frame(kind as u8, payload, &mut out) {
        uart::write(out.get(..n).unwrap_or(&[]));
    }
}

/// One frame in, its reply out: the entry of every served tick (`scripts/no-panic-in-tick`).
#[inline(never)]
#[unsafe(no_mangle)]
pub fn serve_frame(server: &mut Server, kind: u8, payload: &[u8], out: &mut [u8]) -> usize {
    server.handle(kind, payload, out)
}

/// Bytes of stack below the probe's stack pointer painted before each measured tick: more
/// than the largest static bound of `scripts/stack-sizes` (a reading of this many bytes
/// means the tick went at least this deep).
const PAINT_BYTES: usize = 8 * 1024;

/// The word the stack is painted with.
const PAINT: u32 = 0xA5C3_5A3C;

/// The stack each measured tick used [bytes], in the order of `ticks::MEASURED`: the
/// high-water mark of the painted stack below the probe. Written at reset, before the
/// `Boot` frame (this image has no startup code zeroing `.bss`: every entry is written
/// before it is read); read by `scripts/firmware-instructions` through QEMU's monitor.
#[unsafe(no_mangle)]
pub static TICK_STACK_BYTES: [AtomicU32; MEASURED.len()] = [const { AtomicU32::new(0) }; MEASURED.len()];

/// Paints the stack below itself, runs the tick, and records how far down the paint was
/// overwritten. Interrupts are off, so nothing but the tick writes below the stack pointer.
struct StackProbe;

impl Probe for StackProbe {
    #[inline(always)]
    fn measure(&mut self, index: usize, tick: impl FnOnce()) {
        let sp: usize;
        // SAFETY: reads the stack pointer, no side effect
        unsafe { core::arch::asm!("mov {}, sp", out(reg) sp) };
        let bottom = sp - PAINT_BYTES;
        for addr in (bottom..sp).step_by(4) {
            // SAFETY: free stack below the stack pointer (RAM, word aligned), not in use
            unsafe { core::ptr::write_volatile(addr as *mut u32, PAINT) };
        }
        tick();
        // SAFETY: the same words, read back
        let touched = (bottom..sp).step_by(4).find(|&a| unsafe { core::ptr::read_volatile(a as *const u32) } != PAINT);
        if let Some(slot) = TICK_STACK_BYTES.get(index) {
            slot.store((sp - touched.unwrap_or(sp)) as u32, Ordering::Relaxed);
        }
    }
}

/// After reset: the example's tick, one tick of every controller (measured), the `Boot`
/// report, then the frame loop.
#[unsafe(no_mangle)]
extern "C" fn firmware_main() -> ! {
    uart::init();
    let self_test = formation_firmware_example::run_one_tick();
    ticks::run_every_tick(&mut StackProbe);
    send(Kind::Boot, &self_test.to_bits().to_le_bytes());
    let mut deframer = Deframer::new();
    let mut server = Server::new();
    let mut out = [0u8; MAX_FRAME];
    loop {
        if deframer.push(uart::read()) {
            let (kind, payload) = deframer.frame();
            let n = serve_frame(&mut server, kind, payload, &mut out);
            uart::write(out.get(..n).unwrap_or(&[]));
        }
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    send(Kind::Fault, &[0xFF; 12]);
    loop {
        core::hint::spin_loop();
    }
}
