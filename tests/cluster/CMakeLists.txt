# The Slurm test (label `cluster`): a job array of shards on a single-node Slurm, merged and checked
# against a local run. Needs root and slurm-wlm + munge (scripts/setup); .ci/run starts the cluster.
add_test(NAME cluster.SlurmArrayOfShardsMergesIntoTheRunKeysOfOneRun
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test $<TARGET_FILE:voxbench>)
set_tests_properties(cluster.SlurmArrayOfShardsMergesIntoTheRunKeysOfOneRun PROPERTIES LABELS cluster TIMEOUT 600
                                                                                 SKIP_RETURN_CODE 77)
