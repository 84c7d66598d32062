fit_tools = [tools['railfit'], tools['railmodel']]
test('fit_coverage.py', python, args : files('fit_coverage.py'), env : test_env,
  protocol : 'tap', depends : fit_tools, suite : ['scipy', 'fit'],
  timeout : 600)
test('fit_cli.py', python, args : files('fit_cli.py'), env : test_env,
  protocol : 'tap', depends : fit_tools + [tools['railstore']],
  suite : ['cli', 'fit'], timeout : 240)
test('fit_pairing.py', python, args : files('fit_pairing.py'), env : test_env,
  protocol : 'tap', depends : fit_tools, suite : ['cli', 'fit'], timeout : 120)
test('fit_measured.py', python, args : files('fit_measured.py'), env : test_env,
  protocol : 'tap', depends : fit_tools, suite : ['cli', 'fit'], timeout : 240)
test('fit_runaway.py', python, args : files('fit_runaway.py'), env : test_env,
  protocol : 'tap', depends : fit_tools + [tools['railsynth'], tools['railwelch'],
  tools['railpeaks']], suite : ['cli', 'fit'], timeout : 240)
test('fit_synth.py', python, args : files('fit_synth.py'), env : test_env,
  protocol : 'tap', depends : fit_tools + [tools['railsynth'], tools['railwelch'],
  tools['railpeaks']], suite : ['slow', 'fit'], timeout : 1800)
test('fit_input.py', python, args : files('fit_input.py'), env : test_env,
  protocol : 'tap', depends : fit_tools, suite : ['cli', 'fit'], timeout : 240)
test('fit_global.py', python, args : files('fit_global.py'), env : test_env,
  protocol : 'tap', depends : fit_tools + [tools['railsynth'], tools['railwelch'],
  tools['railpeaks']], suite : ['cli', 'fit'], timeout : 300)
test('fit_global_coverage.py', python, args : files('fit_global_coverage.py'),
  env : test_env, protocol : 'tap', depends : fit_tools, suite : ['slow', 'fit'],
  timeout : 1800)
test('fit_peak_sd.py', python, args : files('fit_peak_sd.py'), env : test_env,
  protocol : 'tap', depends : fit_tools, suite : ['cli', 'fit'], timeout : 120)
test('fit_weak.py', python, args : files('fit_weak.py'), env : test_env,
  protocol : 'tap', depends : fit_tools + [tools['railsynth'], tools['railwelch'],
  tools['railpeaks']], suite : ['cli', 'fit'], timeout : 300)
test('fit_corrugated.py', python, args : files('fit_corrugated.py'),
  env : test_env, protocol : 'tap', depends : fit_tools + [tools['railsynth'],
  tools['railwelch'], tools['railpeaks']], suite : ['cli', 'fit'],
  timeout : 300)
