/* Netduino Plus 2 (STM32F405, Cortex-M4F) as QEMU emulates it: 1 MiB flash, 128 KiB SRAM
   (the 64 KiB CCM RAM is left unused). */
MEMORY
{
  FLASH : ORIGIN = 0x08000000, LENGTH = 1M
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
