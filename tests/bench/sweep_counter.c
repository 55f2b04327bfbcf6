/* The cost of taking a cell in rover-mdp-sweep-mpi (docs/sweep.md, "Scale"):
 * every rank does MPI_Fetch_and_op + MPI_Win_flush on one uint64 counter on
 * rank 0, as the runner does per cell, N times; prints the mean time per
 * operation seen by each rank.
 *   mpicc -O2 tests/bench/sweep_counter.c -o /tmp/sweep_counter
 *   mpirun -n 2 --oversubscribe /tmp/sweep_counter 100000
 */
#include <mpi.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
    MPI_Init(&argc, &argv);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    long n = argc > 1 ? atol(argv[1]) : 100000;
    uint64_t *counter = NULL;
    MPI_Win win;
    MPI_Info info;
    MPI_Info_create(&info);
    MPI_Info_set(info, "accumulate_ops", "same_op");
    MPI_Win_allocate(rank == 0 ? (MPI_Aint)sizeof(uint64_t) : 0, sizeof(uint64_t), info, MPI_COMM_WORLD, &counter,
                     &win);
    MPI_Info_free(&info);
    if (rank == 0) *counter = 0;
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Win_lock_all(0, win);
    const uint64_t one = 1;
    uint64_t got = 0;
    double t0 = MPI_Wtime();
    for (long i = 0; i < n; ++i) {
        MPI_Fetch_and_op(&one, &got, MPI_UINT64_T, 0, 0, MPI_SUM, win);
        MPI_Win_flush(0, win);
    }
    double t = MPI_Wtime() - t0;
    MPI_Win_unlock_all(win);
    printf("rank %d: %ld fetch-and-op in %.3f s: %.2f us each (last value %llu)\n", rank, n, t, 1e6 * t / (double)n,
           (unsigned long long)got);
    MPI_Win_free(&win);
    MPI_Finalize();
    return 0;
}
