import sys

from t2t_mdao.cli import main

sys.exit(main())
