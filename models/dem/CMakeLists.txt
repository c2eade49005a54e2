file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(pumpsim_dem STATIC ${SOURCES})
target_link_libraries(pumpsim_dem PUBLIC pumpsim_core pumpsim_analytical OpenMP::OpenMP_CXX PRIVATE pumpsim_warnings)
# sqrt() without the errno branch: the hot loops call it several times a contact; the results
# are the same bits (IEEE sqrt), only the library call for a negative argument goes away.
target_compile_options(pumpsim_dem PRIVATE -fno-math-errno)
# The batched contact laws (engine/contact_batch.cpp) vectorise only if a division or square root may be
# computed for a lane whose result is then not used: no FP traps are relied on anywhere. Their
# loads by index as hardware gathers (GCC's generic tuning emulates them with scalar loads): 2-3 %
# faster on the bench (bench/ab_pumpsim.sh).
set_source_files_properties(engine/contact_batch.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-mtune-ctrl=use_gather_2parts,use_gather_4parts,use_gather")
# The kernel's pair gather (engine/pair_gather.cpp) rounds |d|^2 in both its versions alike: no FMA.
# So do the wall gather (engine/wall_gather.cpp), the half-kicks (engine/half_kick.cpp) and the
# neighbour list's row filter (engine/neighbour_list.cpp): each product and sum rounded alone.
set_source_files_properties(engine/pair_gather.cpp engine/wall_gather.cpp engine/half_kick.cpp engine/neighbour_list.cpp
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
