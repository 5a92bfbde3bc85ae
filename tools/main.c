#include <stdio.h>
#include <string.h>

#include "tools/atomic_file.h"
#include "tools/cli.h"

/* Whatever a command printed is flushed and checked: output lost to a full disk or a closed
 * pipe is a failure, said on standard error, never a silent exit 0. */
static int finish_standard_output(int status)
{
    char message[256];
    bool failed = rs_check_stream(stdout, "standard output", message, sizeof message) != 0;
    if (fclose(stdout) != 0 && !failed) {
        snprintf(message, sizeof message, "standard output: write failed");
        failed = true;
    }
    if (!failed) return status;
    fprintf(stderr, "rollsim: %s\n", message);
    return status == RS_EXIT_OK ? RS_EXIT_FAILURE : status;
}

#ifdef ROLLSIM_WITH_MPI
#include <mpi.h>

/* The commands that spread their runs over processes under mpirun. Only they start MPI (its
 * start-up costs a fraction of a second); under mpirun every process runs the command and only
 * the first writes its output. */
static int spreads_runs(int argc, char **argv)
{
    static const char *const commands[] = {"sweep", "montecarlo", "calibrate"};
    for (size_t i = 0; argc > 1 && i < sizeof commands / sizeof *commands; i++)
        if (strcmp(argv[1], commands[i]) == 0) return 1;
    return 0;
}

int main(int argc, char **argv)
{
    if (!spreads_runs(argc, argv))
        return finish_standard_output(rs_cli_main(argc, argv, stdout, stderr));
    MPI_Init(&argc, &argv);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank != 0) rs_cli_set_secondary();
    FILE *out = rank == 0 ? stdout : fopen("/dev/null", "w");
    int status = rs_cli_main(argc, argv, out ? out : stdout, stderr);
    if (out && out != stdout) fclose(out);
    MPI_Finalize();
    return finish_standard_output(status);
}
#else
int main(int argc, char **argv)
{
    return finish_standard_output(rs_cli_main(argc, argv, stdout, stderr));
}
#endif
