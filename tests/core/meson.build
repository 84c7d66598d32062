foreach name : ['test_stream', 'test_quantity', 'test_fmt17']
  test(name, executable(name, name + '.c', dependencies : rail_core_dep),
    protocol : 'tap', suite : ['unit', 'core'])
endforeach
streamcat = executable('streamcat', 'streamcat.c', dependencies : rail_core_dep)
test('stream_numpy', python, args : files('stream_numpy.py'),
  depends : streamcat, env : test_env, protocol : 'tap',
  suite : ['scipy', 'core'])
