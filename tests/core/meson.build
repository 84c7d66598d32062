# test_dtoa checks tens of millions of numbers with glibc's strtod and
# printf: about 20 s, several times that under the sanitizers on a busy
# machine.
foreach name : ['test_stream', 'test_quantity', 'test_dtoa', 'test_blockset',
    'test_colcheck']
  test(name, executable(name, name + '.c', dependencies : librail_dep),
    protocol : 'tap', suite : ['unit', 'core'],
    timeout : name == 'test_dtoa' ? 300 : 30)
endforeach
test('test_atomicfile', executable('test_atomicfile', 'test_atomicfile.c',
    dependencies : librail_dep, include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'core'])
streamcat = executable('streamcat', 'streamcat.c', dependencies : librail_dep)
test('stream_numpy', python, args : files('stream_numpy.py'),
  depends : streamcat, env : test_env, protocol : 'tap',
  suite : ['scipy', 'core'])
test('dtoa_python', python, args : files('dtoa_python.py'),
  depends : streamcat, env : test_env, protocol : 'tap',
  suite : ['scipy', 'core'], timeout : 120)
sha256sum = executable('sha256sum', 'sha256sum.c', dependencies : librail_dep,
  include_directories : include_directories('../../lib'))
test('sha256_hashlib', python, args : files('sha256_hashlib.py'),
  depends : sha256sum, env : test_env, protocol : 'tap', suite : ['unit', 'core'],
  timeout : 120)
