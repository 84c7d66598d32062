# The EXAMPLES of every man page, run as tests (tests/cli/man_examples.py).
test('man_examples', python, args : files('man_examples.py'),
  depends : tools.values(), env : test_env, protocol : 'tap',
  suite : ['cli'], timeout : 600)
