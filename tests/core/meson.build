# test_fmt17 compares tens of millions of numbers with glibc: about 11 s,
# several times that under the sanitizers on a busy machine.
foreach name : ['test_stream', 'test_quantity', 'test_fmt17']
  test(name, executable(name, name + '.c', dependencies : rail_core_dep),
    protocol : 'tap', suite : ['unit', 'core'],
    timeout : name == 'test_fmt17' ? 180 : 30)
endforeach
streamcat = executable('streamcat', 'streamcat.c', dependencies : rail_core_dep)
test('stream_numpy', python, args : files('stream_numpy.py'),
  depends : streamcat, env : test_env, protocol : 'tap',
  suite : ['scipy', 'core'])
