# The EXAMPLES of every man page, run as tests (tests/cli/man_examples.py).
man_example_deps = []
foreach name, exe : tools
  man_example_deps += exe
endforeach
test('man_examples', python, args : files('man_examples.py'),
  depends : man_example_deps, env : test_env, protocol : 'tap',
  suite : ['cli'], timeout : 600)
test('help_man', python, args : files('help_man.py'),
  depends : man_example_deps, env : test_env, protocol : 'tap',
  suite : ['cli'])
test('units_cli', python, args : files('units_cli.py'),
  depends : man_example_deps, env : test_env, protocol : 'tap',
  suite : ['cli'])
test('params_cli', python, args : files('params_cli.py'),
  depends : man_example_deps, env : test_env, protocol : 'tap',
  suite : ['cli'])
test('out_special', python, args : files('out_special.py'),
  depends : [tools['railplot'], tools['railreport']], env : test_env,
  protocol : 'tap', suite : ['cli'])
test('in_pipes', python, args : files('in_pipes.py'),
  depends : [tools['railplot'], tools['railreport']], env : test_env,
  protocol : 'tap', suite : ['cli'], timeout : 120)
