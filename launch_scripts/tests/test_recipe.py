"""launch_scripts/recipe.sh: a cached output is reused only with the recipe it was made with."""
import os
import subprocess
import tempfile
import unittest

RECIPE_SH = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'recipe.sh')


def sh(script, cwd):
    """(exit code, stdout) of `script` in bash with recipe.sh sourced, in `cwd`."""
    p = subprocess.run(['bash', '-c', '. "%s"\n%s' % (RECIPE_SH, script)], cwd=cwd, capture_output=True, text=True)
    return p.returncode, p.stdout


class Recipe(unittest.TestCase):

    def test_recipe_names_files_by_content(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, 'in.bag'), 'w') as f:
                f.write('a')
            rc, out = sh('recipe --seed 1 model:=in.bag in.bag missing.bag', d)
            self.assertEqual(rc, 0)
            sha = 'ca978112ca1bbdcafac231b39a23dc4da786eff8147c4e72b9807785afee48bb'  # sha256 of "a"
            self.assertEqual(out.splitlines(), ['--seed', '1', 'model:=in.bag sha256:' + sha, 'in.bag sha256:' + sha,
                                                'missing.bag'])
            with open(os.path.join(d, 'in.bag'), 'w') as f:
                f.write('b')
            self.assertNotIn(sha, sh('recipe in.bag', d)[1])

    def test_cached_needs_the_output_and_the_same_recipe(self):
        with tempfile.TemporaryDirectory() as d:
            script = 'want=$(recipe --seed 1 in.bag); cached out.tbnpb out.recipe "$want"'
            with open(os.path.join(d, 'in.bag'), 'w') as f:
                f.write('a')
            self.assertNotEqual(sh(script, d)[0], 0)  # nothing yet
            self.assertEqual(sh('write_recipe out.recipe "$(recipe --seed 1 in.bag)"', d)[0], 0)
            self.assertFalse(os.path.exists(os.path.join(d, 'out.recipe.tmp')))
            self.assertNotEqual(sh(script, d)[0], 0)  # a recipe without its output
            with open(os.path.join(d, 'out.tbnpb'), 'w') as f:
                f.write('model')
            self.assertEqual(sh(script, d)[0], 0)  # the output with its recipe
            self.assertNotEqual(sh(script.replace('--seed 1', '--seed 2'), d)[0], 0)  # other arguments
            with open(os.path.join(d, 'in.bag'), 'w') as f:
                f.write('remade')
            self.assertNotEqual(sh(script, d)[0], 0)  # the input was remade
