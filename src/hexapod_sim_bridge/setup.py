from glob import glob

from setuptools import find_packages, setup

package_name = 'hexapod_sim_bridge'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description='MuJoCo bridge node: the hexapod robot interface over a simulation.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'sim_bridge = hexapod_sim_bridge.bridge_node:main',
            'posture_hold = hexapod_sim_bridge.posture_hold:main',
        ],
    },
)
