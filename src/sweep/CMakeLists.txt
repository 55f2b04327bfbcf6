# Sweeps (docs/sweep.md): the code shared by `rover-mdp sweep` (src/cli) and
# rover-mdp-sweep-mpi (src/sweep-mpi). A client of the public C API only; it
# knows nothing of MPI. Not installed: it is linked into both programs.
add_library(rover-sweep STATIC spec.cpp kinds.cpp run.cpp folder.cpp order.cpp)
target_include_directories(rover-sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rover-sweep PUBLIC rover-mdp nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(rover-sweep PRIVATE -Wall -Wextra -Wpedantic)
