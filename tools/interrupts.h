/* SIGINT and SIGTERM while a batch runs: caught (sigaction) into a flag that the batch reads
 * before each job, so that it stops cleanly, keeps its finished rows and exits 128 + the
 * signal (130, 143). The handler resets itself: a second Ctrl-C ends rollsim at once (every
 * finished row is already in the partial file). */
#ifndef ROLLSIM_TOOLS_INTERRUPTS_H
#define ROLLSIM_TOOLS_INTERRUPTS_H

#include <signal.h>

/* Installs the handlers and clears the flag. */
void rs_interrupts_catch(void);
/* Puts back the handlers there were before. */
void rs_interrupts_release(void);
/* The flag: 0, or the number of the signal caught. */
const volatile sig_atomic_t *rs_interrupt_flag(void);
/* The signal caught since rs_interrupts_catch, or 0. */
int rs_interrupt_signal(void);
/* "SIGINT", "SIGTERM". */
const char *rs_interrupt_name(int signal_number);

#endif
