from glob import glob

from setuptools import find_packages, setup

package_name = 'hexapod_studies'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config/campaigns', glob('config/campaigns/*.yaml')),
        ('share/' + package_name + '/config/tunes', glob('config/tunes/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description=("Studies over runs: the measures of a run, statistics, the paper's report and "
                 'figures, campaigns over terrains, seeds, cases and rates.'),
    license='Apache-2.0',
)
