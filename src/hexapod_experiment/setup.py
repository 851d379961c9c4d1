from glob import glob

from setuptools import find_packages, setup

package_name = 'hexapod_experiment'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config/experiments', glob('config/experiments/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description=('What an experiment is: the config schema (validated at load, errors naming the'
                 " key), the shipped experiments (Table 1's five cases and more), and how a bag "
                 'records one.'),
    license='Apache-2.0',
)
