/* Arm MPS2+ AN386 (Cortex-M4F) as QEMU emulates it: 4 MiB code memory, 4 MiB SRAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
