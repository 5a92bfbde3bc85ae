/* rollsim bench --peer NAME: rollsim against a peer engine (tools/peers/peer.h) on the same
 * vehicle and release state: both rates, their ratio, both outcomes, and each one's outcome with
 * its step halved. */
#ifndef ROLLSIM_TOOLS_BENCH_PEER_H
#define ROLLSIM_TOOLS_BENCH_PEER_H

#include <stdio.h>

#include "sim/base/units.h"
#include "sim/scenario.h"

/* runs: rollovers per engine (0: as many as fit in budget seconds each). Returns an RS_EXIT_*
 * status; an unknown or absent peer is RS_EXIT_USAGE with the names that are built in. */
int rs_bench_peer(const rs_scenario *scenario, const char *peer, long runs, double budget,
                  rs_unit_system units, FILE *out, FILE *err);

/* One line: the peers built in and how to get mujoco when it is not. */
void rs_bench_peer_help(FILE *out);

#endif
