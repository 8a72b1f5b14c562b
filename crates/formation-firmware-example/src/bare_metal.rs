//! Startup, vector table, fault handlers, the USART and the frame loop of the image.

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

/// After reset: the example's tick, the `Boot` report, then the frame loop.
#[unsafe(no_mangle)]
extern "C" fn firmware_main() -> ! {
    uart::init();
    let self_test = formation_firmware_example::run_one_tick();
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
