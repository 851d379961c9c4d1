from setuptools import find_packages, setup

package_name = 'hexapod_lx16a'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['data/*.yaml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', ['hexapod_lx16a/data/servos_lx16a.yaml']),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description='Hiwonder LX-16A bus-servo driver of the hexapod robot interface.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'lx16a_driver = hexapod_lx16a.driver_node:main',
        ],
    },
)
