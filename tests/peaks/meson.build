test('test_find_peaks', executable('test_find_peaks', 'test_find_peaks.c',
    dependencies : librail_dep),
  protocol : 'tap', suite : ['unit', 'peaks'])
foreach t : ['peaks_scipy.py']
  test(t, python, args : files(t), env : test_env, protocol : 'tap',
    depends : tools['railpeaks'], suite : ['scipy', 'peaks'], timeout : 120)
endforeach
test('peaks_bounds.py', python, args : files('peaks_bounds.py'),
  env : test_env, protocol : 'tap', depends : tools['railpeaks'],
  suite : ['cli', 'peaks'])
test('peaks_cli.py', python, args : files('peaks_cli.py'), env : test_env,
  protocol : 'tap', depends : tools['railpeaks'], suite : ['cli', 'peaks'])
