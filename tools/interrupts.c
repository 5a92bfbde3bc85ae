#include "tools/interrupts.h"

#include <string.h>

static volatile sig_atomic_t caught;
static struct sigaction previous_int, previous_term;

static void note_signal(int signal_number)
{
    caught = signal_number;
}

void rs_interrupts_catch(void)
{
    caught = 0;
    struct sigaction action;
    memset(&action, 0, sizeof action);
    action.sa_handler = note_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;   /* a second signal does what it would without rollsim */
    sigaction(SIGINT, &action, &previous_int);
    sigaction(SIGTERM, &action, &previous_term);
}

void rs_interrupts_release(void)
{
    sigaction(SIGINT, &previous_int, NULL);
    sigaction(SIGTERM, &previous_term, NULL);
}

const volatile sig_atomic_t *rs_interrupt_flag(void)
{
    return &caught;
}

int rs_interrupt_signal(void)
{
    return (int)caught;
}

const char *rs_interrupt_name(int signal_number)
{
    return signal_number == SIGINT ? "SIGINT" : signal_number == SIGTERM ? "SIGTERM" : "a signal";
}
