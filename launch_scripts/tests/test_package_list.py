"""The setup script's Debian package list names real, installable packages."""
import os
import subprocess
import unittest

LIST = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'debian-packages.txt')


def packages():
    names = []
    with open(LIST) as f:
        for line in f:
            name = line.split('#', 1)[0].strip()
            if name:
                names.append(name)
    return names


class PackageList(unittest.TestCase):

    def test_list_is_clean(self):
        names = packages()
        self.assertGreater(len(names), 10, 'the list in %s looks empty' % LIST)
        dupes = sorted({n for n in names if names.count(n) > 1})
        self.assertEqual(dupes, [], 'listed twice: %s' % dupes)
        bad = [n for n in names if n.lower() != n or ' ' in n]
        self.assertEqual(bad, [], 'not Debian package names: %s' % bad)

    def test_apt_resolves_every_name(self):
        # A misspelt or vanished name makes apt-get fail ("Unable to locate package").
        proc = subprocess.run(['apt-get', 'install', '--dry-run', '--no-install-recommends', '-qq'] + packages(),
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                              env=dict(os.environ, LC_ALL='C'), timeout=300)
        self.assertEqual(proc.returncode, 0, 'apt-get --dry-run failed:\n%s' % proc.stdout[-3000:])
