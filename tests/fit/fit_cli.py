from railtest import Tap
t = Tap()
t.done()
