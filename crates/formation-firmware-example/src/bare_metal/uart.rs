//! STM32F4 USART1 by polling (QEMU's `stm32f2xx_usart`; on a board also set the baud rate
//! in BRR and enable the clock in RCC_APB2ENR, which QEMU does not model).

/// USART1's base address.
const USART1: usize = 0x4001_1000;
/// Status register.
const SR: usize = USART1;
/// Data register.
const DR: usize = USART1 + 0x04;
/// Control register 1.
const CR1: usize = USART1 + 0x0C;
/// SR: a byte was received.
const RXNE: u32 = 1 << 5;
/// SR: the transmit register is empty.
const TXE: u32 = 1 << 7;
/// CR1: USART enable, transmitter enable, receiver enable.
const UE_TE_RE: u32 = (1 << 13) | (1 << 3) | (1 << 2);

fn load(addr: usize) -> u32 {
    // SAFETY: a USART1 register, mapped on the STM32F405
    unsafe { core::ptr::read_volatile(addr as *const u32) }
}

fn store(addr: usize, v: u32) {
    // SAFETY: a USART1 register, mapped on the STM32F405
    unsafe { core::ptr::write_volatile(addr as *mut u32, v) }
}

/// Enables the transmitter and the receiver.
pub fn init() {
    store(CR1, UE_TE_RE);
}

/// Waits for one byte.
pub fn read() -> u8 {
    while load(SR) & RXNE == 0 {}
    (load(DR) & 0xFF) as u8
}

/// Sends `bytes`, waiting for the transmit register before each.
pub fn write(bytes: &[u8]) {
    for &b in bytes {
        while load(SR) & TXE == 0 {}
        store(DR, u32::from(b));
    }
}
