# maggi_run: compile an emitted header into a shared object, load it, integrate scenes
# (Boost.Odeint), work-precision. The CLI links it for `simulate` and `work-precision`.
find_package(Boost 1.66 REQUIRED)  # header-only: Odeint, uBLAS (rosenbrock4), Math (quadrature)
# SUNDIALS CVODE (Debian's libsundials-dev) for cvode_adams and cvode_bdf
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
set(maggi_sundials_libs)
foreach(lib sundials_cvode sundials_nvecserial sundials_sunlinsoldense sundials_sunmatrixdense)
  find_library(SUNDIALS_${lib}_LIBRARY NAMES ${lib} REQUIRED)
  list(APPEND maggi_sundials_libs ${SUNDIALS_${lib}_LIBRARY})
endforeach()

add_library(maggi_run STATIC
  compiled_model.cpp
  cvode.cpp
  evaluator.cpp
  free_sled.cpp
  integrate.cpp
  linearize.cpp
  linearize_command.cpp
  model_source.cpp
  mpi.cpp
  report.cpp
  scene.cpp
  session.cpp
  simulate.cpp
  sweep.cpp
  sweep_command.cpp
  time_function.cpp
  work_precision.cpp)
# headers are included as "run/..." like the stages' ("driver/...")
target_include_directories(maggi_run PUBLIC ${PROJECT_SOURCE_DIR}/src)
# Eigen is public: linearize.hpp hands out its matrices
target_link_libraries(maggi_run PUBLIC maggi_core Eigen3::Eigen PRIVATE Boost::headers CLI11::CLI11 fmt::fmt
                      yaml-cpp ${maggi_sundials_libs} ${CMAKE_DL_LIBS})
target_include_directories(maggi_run SYSTEM PRIVATE ${SUNDIALS_INCLUDE_DIR})
maggi_warnings(maggi_run)
# Boost 1.74's uBLAS (needed by odeint's rosenbrock4) calls std::allocator::construct, removed in
# C++20: this one file is compiled as C++17 (its interface, integrate.hpp, is plain C++17).
set_source_files_properties(integrate.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")

# sweep under mpirun (issue 17): optional; without MPI, mpi.cpp is the one-process case and a
# binary started by mpirun says so
set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only (no deprecated C++ bindings)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  message(STATUS "sweep: MPI found (MPI ${MPI_CXX_VERSION}): maggi-gen sweep runs under mpirun")
  target_link_libraries(maggi_run PRIVATE MPI::MPI_CXX)
  set_source_files_properties(mpi.cpp PROPERTIES COMPILE_DEFINITIONS MAGGI_HAVE_MPI=1)
  # for tests/ (a sibling directory does not see this one's variables)
  set(MAGGI_SWEEP_MPIEXEC "${MPIEXEC_EXECUTABLE}" CACHE INTERNAL "mpirun for the sweep_mpi test")
else()
  message(STATUS "sweep: MPI not found (libopenmpi-dev): maggi-gen sweep runs threads only")
  set(MAGGI_SWEEP_MPIEXEC "" CACHE INTERNAL "mpirun for the sweep_mpi test")
endif()
