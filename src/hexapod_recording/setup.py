from setuptools import find_packages, setup

package_name = 'hexapod_recording'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description=('Recording and reading runs: the lossless recorder node (in the lockstep tick '
                 'barrier), rosbag2/MCAP writing and reading, the MCAP scanner and recovery, tick '
                 'bookkeeping.'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'recorder = hexapod_recording.recorder_node:main',
        ],
    },
)
