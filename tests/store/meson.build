# The store: C unit tests on the library, h5py checks of the layout, the
# concurrency and crash tests (slow), and the CLI through railwelch -o.
test('test_store', executable('test_store', 'test_store.c',
  dependencies : [librail_dep, hdf5_dep]),
  protocol : 'tap', suite : ['unit', 'store'])
test('test_recname', executable('test_recname', 'test_recname.c',
  dependencies : [librail_dep]),
  protocol : 'tap', suite : ['unit', 'store'])
test('test_srcname', executable('test_srcname', 'test_srcname.c',
  dependencies : [librail_dep], include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'store'])
foreach t : ['store_h5py', 'store_cli', 'store_integrity', 'store_hostile',
    'store_names', 'store_group', 'store_flushfail', 'store_spool',
    'store_check', 'store_recipes', 'store_merge_copy', 'slurm_sizing']
  test(t, python, args : files(t + '.py'), env : test_env,
    protocol : 'tap', suite : ['scipy', 'store'], timeout : 120,
    depends : [tools['railstore'], tools['railwelch'], tools['railpeaks'],
      tools['railmatch'], tools['railsynth']])
endforeach
test('store_crash', python, args : files('store_crash.py'), env : test_env,
  protocol : 'tap', suite : ['slow', 'store'], timeout : 300,
  depends : [tools['railstore']])
test('store_parallel', python, args : files('store_parallel.py'),
  env : test_env, protocol : 'tap', suite : ['slow', 'store'], timeout : 300,
  depends : [tools['railstore']])
# The shipped Slurm script on a cluster of one node that the test starts
# (munged, slurmctld, slurmd from .ci/packages), a task killed, recovered.
test('store_slurm', python, args : files('store_slurm.py'), env : test_env,
  protocol : 'tap', suite : ['slow', 'store'], timeout : 600,
  depends : [tools['railstore'], tools['railwelch'], tools['railpeaks'],
    tools['railmatch'], tools['railsynth']])
