test('plot_files', python, args : files('plot_files.py'),
  depends : tools['railplot'], env : test_env, protocol : 'tap',
  suite : ['cli', 'plot'], timeout : 120)
