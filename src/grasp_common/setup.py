from setuptools import find_packages, setup

package_name = 'grasp_common'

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
    maintainer='Grasp cell developers',
    maintainer_email='cell@example.org',
    description='Parameter declarations from one table; the shared node main.',
    license='Apache-2.0',
    tests_require=['pytest'],
)
