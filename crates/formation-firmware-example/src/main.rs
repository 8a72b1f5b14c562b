//! The image: on reset it enables the FPU, runs the size example's P0 tick, then one tick of
//! every controller with a stack probe around it (`ticks::run_every_tick`, counted by
//! `scripts/firmware-instructions`), reports the first (a `Boot` frame), then serves
//! `formation_wire` frames over USART1 for ever: configure a drone's P0 controller, tick
//! it, reply with its command. Fault handlers report a `Fault`
//! frame and stop. Board: QEMU's `netduinoplus2` (STM32F405: the memory map of `link.x`,
//! USART1 at 0x4001_1000). Build with
//! `cargo build -p formation-firmware-example --target thumbv7em-none-eabihf --release`.
//!
//! On the host (clippy, `cargo test --workspace`) it is an ordinary program that prints
//! the example's command, so it is checked everywhere and only linked bare-metal for the target.
#![no_std]
#![cfg_attr(target_os = "none", no_main)]
// an image needs exported symbols, a placed vector table and device registers
#![allow(unsafe_code)]

#[cfg(not(target_os = "none"))]
extern crate std;

#[cfg(target_os = "none")]
mod bare_metal;

#[cfg(not(target_os = "none"))]
fn main() {
    std::println!("one P0 tick in f32: thrust command {} N", formation_firmware_example::run_one_tick());
}
